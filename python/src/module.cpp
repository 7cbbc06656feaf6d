// The kinema._kinema extension: kinema.load, kinema.Error, kinema.Gpu and the
// version; the classes are bound in bind_rig.cpp and bind_document.cpp.
#include "bindings.h"
#include "kinema/runtime/error.h"
#include "kinema/version.h"

namespace kinema::python {

std::shared_ptr<Gpu> default_gpu() {
  static std::mutex made;
  static std::shared_ptr<Gpu> gpu;
  std::lock_guard<std::mutex> lock(made);
  if (!gpu) gpu = std::make_shared<Gpu>();
  return gpu;
}

namespace {

// kinema.Error, made once; never freed, as Python may raise it until exit.
PyObject* error_type = nullptr;

void translate(std::exception_ptr thrown) {
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const Error& e) {
    py::object error = py::reinterpret_borrow<py::object>(error_type)(e.what());
    error.attr("file") = e.file();
    error.attr("place") = e.place();
    error.attr("problem") = e.problem();
    PyErr_SetObject(error_type, error.ptr());
  }
}

}  // namespace

PYBIND11_MODULE(_kinema, m) {
  m.doc() = "Kinema's engine, GPU skinner and documents (see the kinema package).";
  m.attr("__version__") = KINEMA_VERSION;

  error_type = PyErr_NewExceptionWithDoc(
      "kinema.Error",
      "A problem with a file or input, as the command line prints it (\"FILE: place: problem\").\n"
      "Attributes: file, place (may be empty), problem.",
      PyExc_Exception, nullptr);
  m.attr("Error") = py::handle(error_type);
  py::register_exception_translator(&translate);

  py::class_<Gpu, std::shared_ptr<Gpu>>(m, "Gpu", R"(A Vulkan device (a real GPU or Mesa's lavapipe), reused by every call given it,
so that skinning many poses costs a dispatch each. Raises kinema.Error when no
Vulkan device is usable. Validation layers are on with KINEMA_VALIDATION=1.)")
      .def(py::init([] {
        py::gil_scoped_release unlocked;
        return std::make_shared<Gpu>();
      }))
      .def_static("default", &default_gpu, "the device calls use when given none (made at first use)")
      .def_property_readonly("device_name", [](const Gpu& g) { return g.context.device_name(); })
      .def_property_readonly("validation", [](const Gpu& g) { return g.context.validation_enabled(); },
                             "whether the Vulkan validation layer is on")
      .def_property_readonly("validation_messages", [](const Gpu& g) { return g.context.validation_messages(); },
                             "messages the validation layer has given so far (each is printed on stderr)")
      .def("__repr__", [](const Gpu& g) { return "<kinema.Gpu \"" + g.context.device_name() + "\">"; });

  bind_rig(m);
  bind_document(m);

  m.def(
      "load",
      [](const std::string& path) {
        auto rig = std::make_shared<Rig>();
        {
          py::gil_scoped_release unlocked;
          rig->file = std::make_shared<const OpenedFile>(open_rig_or_document(path));
        }
        return rig;
      },
      py::arg("path"),
      R"(Loads a rig (course .json, .gltf, .glb) or a Kinema document (.kinema) as a kinema.Rig.
Raises kinema.Error naming the file and the problem.)");
}

}  // namespace kinema::python

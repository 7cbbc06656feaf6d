#pragma once
// The Python module's C++ side, shared by its files: a rig as Python holds it,
// the GPU device, and the conversions between numpy and the engine.
//
//   module.cpp         kinema.load, kinema.Error, __version__, the GPU device
//   bind_rig.cpp       kinema.Rig: arrays, pose, tips, ik, render, playblast
//   bind_document.cpp  kinema.Document: open, edit through the document's commands, save, export
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "kinema/document/opened_file.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"

namespace kinema::python {

namespace py = pybind11;

// kinema.Gpu: one Vulkan device, reused by every call given it. Vulkan wants
// a queue used by one thread at a time, so work on it takes `mutex`.
struct Gpu {
  gpu::Context context;
  std::mutex mutex;
};

// The device used when a call names none: made at first use, kept until exit.
std::shared_ptr<Gpu> default_gpu();

// kinema.Rig: a loaded rig or document, never changed after loading (so that
// numpy views of it stay valid and threads may pose it at once), and the
// GPU skinner of the last device it was posed on.
struct Rig {
  std::shared_ptr<const OpenedFile> file;
  std::mutex skinner_mutex;
  std::shared_ptr<Gpu> skinner_gpu;
  std::unique_ptr<gpu::GpuSkinner> skinner;

  const Model& model() const { return file->model; }
};

// An item given by name (a str) or by index among `names`, or a ValueError:
// "no WHAT named "x" in WHERE" / "no WHAT 7 in WHERE (it has N)".
int name_or_index(const py::handle& given, const std::vector<std::string>& names, const std::string& what,
                  const std::string& where);

// A bone given by name or index, or a ValueError naming what exists.
int bone_index(const Model& model, const py::handle& bone);

// A morph target as (set, target), each given by name or index the way
// `kinema pose --morph` names them (morph_names.h), or a ValueError.
std::pair<int, int> morph_target_of(const Model& model, const py::handle& mesh, const py::handle& target);

// An (n, 3) float64 array as a vector of rows, or a ValueError that names `what`.
std::vector<Eigen::Vector3d> rows3(const py::handle& array, const char* what);

// A read-only numpy view of an Eigen matrix that `owner` keeps alive (no copy).
template <typename Matrix>
py::array view_of(const Matrix& m, const py::handle& owner) {
  using Scalar = typename Matrix::Scalar;
  py::array array(py::dtype::of<Scalar>(), {m.rows(), m.cols()},
                  {Eigen::Index(sizeof(Scalar)), Eigen::Index(sizeof(Scalar)) * m.rows()}, m.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

// A numpy array of the given shape that owns a vector moved into it (no copy).
template <typename T>
py::array owning_array(std::vector<T>&& values, const std::vector<py::ssize_t>& shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(py::dtype::of<T>(), shape, owned->data(), free_it);
}

// A numpy array that owns an Eigen matrix moved into it (no copy).
template <typename Matrix>
py::array owning_array(Matrix&& m) {
  using Plain = std::decay_t<Matrix>;
  auto* owned = new Plain(std::forward<Matrix>(m));
  py::capsule free_it(owned, [](void* p) { delete static_cast<Plain*>(p); });
  using Scalar = typename Plain::Scalar;
  return py::array(py::dtype::of<Scalar>(), {owned->rows(), owned->cols()},
                   {Eigen::Index(sizeof(Scalar)), Eigen::Index(sizeof(Scalar)) * owned->rows()}, owned->data(),
                   free_it);
}

void bind_rig(py::module_& m);
void bind_document(py::module_& m);

}  // namespace kinema::python

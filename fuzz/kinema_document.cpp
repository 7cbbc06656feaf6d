// .kinema documents: the input is the document's text. It is read onto the
// default scene (document_from_json, every field checked against that rig),
// then opened from a file (open_document), where its "rig" may name the
// default scene's figure.json lying beside it.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fuzz_support.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::shared_ptr<const kinema::Model> rig = [] {
    for (const char* file : {"figure.json", "figure.ply", "figure.dmat"})
      kinema::fuzz::copy_to_scratch(std::string("assets/default/") + file);
    return std::make_shared<const kinema::Model>(
        kinema::load_course_rig(kinema::fuzz::scratch_folder() + "/figure.json"));
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    kinema::Document doc = kinema::make_document(rig);
    kinema::document_from_json(text, "fuzz.kinema", doc);
  } catch (const kinema::Error&) {
  }
  try {
    kinema::open_document(kinema::fuzz::scratch_file("fuzz.kinema", data, size));
  } catch (const kinema::Error&) {
  }
  return 0;
}

// glTF loader, .gltf and .glb alike (parse_gltf_document tells them apart by
// the GLB magic, not the name): the input is the whole file.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    kinema::load_gltf(kinema::fuzz::scratch_file("fuzz.gltf", data, size));
  } catch (const kinema::Error&) {
  }
  return 0;
}

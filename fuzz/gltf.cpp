// glTF loader, .gltf and .glb alike (parse_gltf_document tells them apart by
// the GLB magic, not the name), then the export from that file as its source
// (which reads what the loader reads past: the other attributes, materials,
// images, extensions), and every texture's pixels: the input is the whole file.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string path = kinema::fuzz::scratch_file("fuzz.gltf", data, size);
    const kinema::Model model = kinema::load_gltf(path);
    // Pixels decode on first use, which loading no longer is: ask, so that
    // the image decoder stays fuzzed.
    for (const kinema::Texture& texture : model.textures) {
      try {
        texture.rgba();
      } catch (const kinema::Error&) {
      }
    }
    kinema::GltfExportJob job;
    job.model = &model;
    for (std::size_t k = 0; k < model.clips.size(); ++k) job.clips.push_back(static_cast<int>(k));
    job.fps = 10.0;  // few samples per input: the fuzzer is after the reading, not the sampling
    job.binary = size % 2 == 0;
    job.source = path;
    job.Run();
  } catch (const kinema::Error&) {
  }
  return 0;
}

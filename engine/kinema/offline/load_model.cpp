#include "kinema/offline/load_model.h"

#include <algorithm>
#include <filesystem>

#include "kinema/offline/load_assimp.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"

namespace kinema {

Model load_model(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".json") return load_course_rig(path);
  if (extension == ".gltf" || extension == ".glb") return load_gltf(path);
  if (assimp_reads(extension)) return load_assimp(path);
  throw Error(path, "", "unknown file type \"" + extension +
                            "\" (expected .json, .gltf, .glb, .fbx, .dae, .bvh, .obj or .ply, or a .kinema document)");
}

}  // namespace kinema

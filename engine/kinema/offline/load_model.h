#pragma once
// Loads a rig, choosing the loader by extension: .json (course rig, SPEC §6),
// .gltf / .glb (glTF 2.0), .fbx / .dae / .bvh / .obj / .ply (through Assimp,
// load_assimp.h). Throws kinema::Error naming the file and the problem.
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

Model load_model(const std::string& path);

}  // namespace kinema

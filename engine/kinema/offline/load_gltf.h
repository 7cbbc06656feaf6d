#pragma once
// Loads a glTF 2.0 file (.gltf with embedded or external buffers, or .glb):
// every skin's joints become bones (SPEC §4), the skinned primitives' vertices
// become the mesh (by node index, then primitive, then vertex, unwelded),
// every animation becomes a clip played back exactly.
//
// Inputs:
//   path  the .gltf or .glb file
// Outputs:
//   returns  the model (W empty; influences in skin)
// Throws kinema::Error for every malformed input, naming the file and place.
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

Model load_gltf(const std::string& path);

}  // namespace kinema

#pragma once
// What a glTF file holds that Kinema reads past: the parts the editor neither
// shows nor edits. `kinema info` lists them as not used; an export from the
// file keeps them as they came, and an export rebuilt from the model
// (export_gltf.h), which cannot hold them, names each kind it leaves out
// (SPEC §4: never dropped silently).
//
// Inputs:
//   gltf  a parsed document (load_gltf has accepted it)
// Outputs:
//   returns  one line per kind of part, saying what and where, e.g.
//            "vertex attribute COLOR_0 (meshes[0].primitives[0])",
//            "2 cameras (cameras[0] \"Camera\", cameras[1])"; empty when
//            Kinema keeps everything the file holds
//
// Named: cameras; KHR_lights_punctual lights; vertex attributes other than
// POSITION, NORMAL, TEXCOORD_0 and JOINTS_n/WEIGHTS_n; morph target TANGENT
// deltas; material parts other than the base colour factor and texture and
// the metallic and roughness factors (normal, occlusion, emissive and
// metallic-roughness textures, an emissive factor, doubleSided, alpha modes,
// material extensions); empty nodes (no mesh, not a joint: a rebuilt export
// bakes their transforms into the joints and parts below them); names of
// skinned mesh nodes and meshes (a rebuilt export merges skinned meshes into one); scenes
// past the first; extensions used that Kinema does not honour; and extras
// other than Kinema's own and mesh.extras.targetNames.
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace kinema {

std::vector<std::string> gltf_unkept_features(const tinygltf::Model& gltf);

}  // namespace kinema

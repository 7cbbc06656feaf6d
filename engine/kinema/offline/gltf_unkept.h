#pragma once
// What a glTF file holds that Kinema reads past: the parts that neither the
// editor shows nor `kinema export` writes back (SPEC §4: what cannot be kept
// is named, never dropped silently). `kinema info` lists them, `kinema export`
// and the editor's export say they were left out.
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
// material extensions); empty nodes (no mesh, not a joint: the export bakes
// their transforms into the joints and parts below them); names of skinned
// mesh nodes and meshes (the export merges skinned meshes into one); scenes
// past the first; extensions used that Kinema does not honour; and extras
// other than Kinema's own and mesh.extras.targetNames.
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace kinema {

std::vector<std::string> gltf_unkept_features(const tinygltf::Model& gltf);

}  // namespace kinema

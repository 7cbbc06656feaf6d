#pragma once
// How a glTF file's nodes carry the rig load_gltf makes of it: the node tree
// with each node's rest transform, and the node of every bone, in the bones'
// order (the joints of each skin, then the rigid parts). A bone's pose
// transform is G(node) · inverse_bind, so export writes a pose back as
// G(node) = T_bone · bind.
//
// Inputs:
//   path  the file, for errors
//   gltf  its parsed document
// Outputs:
//   returns  nodes: a transform animation without channels (node_parent,
//            node_rest, node_matrix, node_has_matrix, bone_node,
//            inverse_bind, bind), prepared for sample_node_locals; order:
//            every node, parents first (depth-first, children in file
//            order); bone_names: each bone's name as load_gltf gives it
// Throws what load_gltf throws for a malformed node tree or skin.
#include <string>
#include <tiny_gltf.h>
#include <vector>

#include "kinema/runtime/transform_animation.h"

namespace kinema {

struct GltfRigNodes {
  TransformAnimation nodes;
  std::vector<int> order;
  std::vector<std::string> bone_names;
};

GltfRigNodes gltf_rig_nodes(const std::string& path, const tinygltf::Model& gltf);

}  // namespace kinema

#pragma once
// A loaded rig: skeleton, rest mesh, skinning weights, clips and IK effectors.
// Loaders (offline/) produce it; every command, the GPU layer and the editor
// consume it. All positions are in the rig's rest (bind) space.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"
#include "kinema/runtime/clip.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/ik_target.h"
#include "kinema/runtime/material.h"
#include "kinema/runtime/morph_targets.h"

namespace kinema {

// A mesh that follows one bone rigidly (a glTF mesh node without a skin): its
// vertices and faces are contiguous ranges of the model's V and F, and each of
// its vertices has weight 1 on `bone`.
struct RigidPart {
  int bone = -1;
  int first_vertex = 0, vertex_count = 0;
  int first_face = 0, face_count = 0;
};

struct Model {
  std::string path;    // the file it was loaded from
  std::string format;  // "course" or "gltf"
  Skeleton skeleton;
  Eigen::MatrixXd V;   // #V×3 rest positions
  Eigen::MatrixXi F;   // #F×3 triangles, 0-based
  Eigen::MatrixXd N;   // #V×3 unit rest normals (area-weighted face normals)
  Eigen::MatrixXd W;   // #V×#weights dense weights (course rigs); empty for glTF
  CompactSkin skin;    // per-vertex influences for both formats
  std::vector<Clip> clips;
  std::vector<int> ik_effectors;  // bones whose tips IK constrains by default
  std::vector<IkTarget> ik_targets;  // targets saved with the rig (a file Kinema exported)
  int renormalised_vertices = 0;  // vertices whose weights summed off 1 by > 1e-3
  std::vector<RigidPart> rigid_parts;  // glTF only; by vertex order
  std::vector<MorphSet> morphs;        // glTF only; morph targets of each mesh node that has them
  // Appearance (glTF only; empty for course rigs, which are drawn as clay):
  Eigen::MatrixXd UV;              // #V×2 TEXCOORD_0, (0,0) the image's top left; empty when no primitive has one
  std::vector<int> face_material;  // #F index into materials, -1 for none; empty when the file has no materials
  std::vector<Material> materials;
  std::vector<Texture> textures;
  // What the file holds that Kinema reads past (an export from the file keeps
  // it as it came), one line per kind with its places (glTF: gltf_unkept.h).
  std::vector<std::string> unkept;
  // How the file was read, one line each, for kinema info: the mesh
  // compression a glTF file used (decoded on load), the importer and the
  // units and axes of a file Assimp read (load_assimp.h).
  std::vector<std::string> read_notes;
  // A document's model whose skeleton was edited (bones added, moved or
  // renamed, document_model.h): the glTF export rebuilds the file rather than
  // writing into the rig's own, whose nodes are the old skeleton.
  bool skeleton_edited = false;
};

}  // namespace kinema

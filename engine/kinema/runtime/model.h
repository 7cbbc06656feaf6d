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

namespace kinema {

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
};

}  // namespace kinema

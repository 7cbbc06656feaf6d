#pragma once
// A bone of the course model (SPEC §1) and a skeleton, a list of bones.
//
// The canonical bone lies on +x with its tail at the origin and its tip at
// (length, 0, 0). rest_T maps the canonical bone to the rest bone; the pose
// angles xzx = (twist, bend, twist) are in degrees, clamped by the editor and
// the IK solvers into [xzx_min, xzx_max]. Pose transform:
//   T_i = T_parent · motion_i · rest_T_i · R(xzx_i) · rest_T_i⁻¹
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

namespace kinema {

struct Bone {
  std::string name;
  int parent = -1;        // index of the parent bone, -1 for a root
  int weight_index = -1;  // column of the dense weight matrix, -1 for none
  Eigen::Affine3d rest_T = Eigen::Affine3d::Identity();  // rigid, canonical -> rest
  double length = 0.0;                                    // model units
  Eigen::Vector3d xzx = Eigen::Vector3d::Zero();          // degrees
  Eigen::Vector3d xzx_min = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d xzx_max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // A glTF clip's own motion of the bone as its parent sees it (T_parent⁻¹ ·
  // T_clip, see sample_bone_motion), applied before the angles so that they
  // edit the clip rather than replace it. The identity for course rigs and
  // whenever no glTF clip plays: SPEC §1 exactly.
  Eigen::Affine3d motion = Eigen::Affine3d::Identity();
};

using Skeleton = std::vector<Bone>;

// Pose transforms, one per bone: rigid maps from rest space to pose space.
using Transforms = std::vector<Eigen::Affine3d>;

}  // namespace kinema

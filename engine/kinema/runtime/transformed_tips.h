#pragma once
// Tip positions of chosen bones in pose space (SPEC §1):
// x_i = T_i · rest_T_i · (length_i, 0, 0, 1)ᵀ.
//
// Inputs:
//   skeleton  #bones list of bones with pose angles
//   b         #b indices of the bones whose tips are wanted
// Outputs:
//   returns   3·#b stacked tips [x_b0; y_b0; z_b0; x_b1; ...]
#include <Eigen/Core>

#include "kinema/runtime/bone.h"

namespace kinema {

Eigen::VectorXd transformed_tips(const Skeleton& skeleton, const Eigen::VectorXi& b);

// The same from pose transforms already computed by forward_kinematics.
Eigen::VectorXd transformed_tips(const Skeleton& skeleton, const Transforms& T,
                                 const Eigen::VectorXi& b);

// Tip of one bone in rest space: rest_T · (length, 0, 0).
Eigen::Vector3d rest_tip(const Bone& bone);

}  // namespace kinema

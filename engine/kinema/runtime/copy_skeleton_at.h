#pragma once
// A copy of a skeleton with its pose angles replaced.
//
// Inputs:
//   skeleton  #bones list of bones
//   A         3·#bones stacked angles [θ1, θ2, θ3] bone by bone, degrees
// Outputs:
//   returns   the skeleton with bone i's xzx = A.segment<3>(3 i)
#include <Eigen/Core>

#include "kinema/runtime/bone.h"

namespace kinema {

Skeleton copy_skeleton_at(const Skeleton& skeleton, const Eigen::VectorXd& A);

// The stacked angles of a skeleton, the inverse of copy_skeleton_at.
Eigen::VectorXd skeleton_angles(const Skeleton& skeleton);

}  // namespace kinema

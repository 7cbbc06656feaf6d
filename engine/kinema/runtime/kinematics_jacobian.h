#pragma once
// Jacobian of end-effector tips with respect to every pose angle, by forward
// finite differences on a copy of the skeleton: the seed's method (SPEC §3).
// Each column costs one forward-kinematics pass; analytic_kinematics_jacobian
// gives the same matrix in one pass.
//
// Inputs:
//   skeleton  #bones list of bones at the pose where J is wanted
//   b         #b indices of the end-effector bones
// Outputs:
//   J         3·#b × 3·#bones, J(3i+c, 3j+d) = ∂x_{b_i,c} / ∂θ_{j,d}, per degree,
//             by (x(θ + h·e) − x(θ)) / h with h = 1e-7 degrees
#include <Eigen/Core>

#include "kinema/runtime/bone.h"

namespace kinema {

void kinematics_jacobian(const Skeleton& skeleton, const Eigen::VectorXi& b, Eigen::MatrixXd& J);

}  // namespace kinema

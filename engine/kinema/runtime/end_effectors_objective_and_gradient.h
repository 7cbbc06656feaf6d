#pragma once
// The IK objective of the seed (SPEC §3) as functions of the stacked angles A:
//   f(A)      = Σ_i ‖x_{b_i}(A) − q_i‖²
//   grad_f(A) = 2 Jᵀ (x(A) − q), J by finite differences (kinematics_jacobian,
//               the seed) or in closed form (analytic_kinematics_jacobian)
//   proj_z(A)   clamps each angle into [xzx_min, xzx_max] of its bone
//
// Inputs:
//   skeleton  #bones list of bones (rest frames, lengths, limits); the
//             functions keep a reference to it, so it must outlive them
//   b         #b end-effector bones
//   xb0       3·#b stacked goal positions q, pose space
//   analytic  false: the seed's finite-difference Jacobian; true: the analytic one
// Outputs:
//   f, grad_f, proj_z  as above, on 3·#bones vectors
#include <Eigen/Core>
#include <functional>

#include "kinema/runtime/bone.h"

namespace kinema {

void end_effectors_objective_and_gradient(
    const Skeleton& skeleton, const Eigen::VectorXi& b, const Eigen::VectorXd& xb0,
    std::function<double(const Eigen::VectorXd&)>& f,
    std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
    std::function<void(Eigen::VectorXd&)>& proj_z, const bool analytic = false);

}  // namespace kinema

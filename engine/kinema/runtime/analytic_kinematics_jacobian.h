#pragma once
// Jacobian of end-effector tips with respect to every pose angle, in closed
// form from one forward-kinematics pass (the same matrix kinematics_jacobian
// approximates by finite differences).
//
// Each Euler angle of bone j is a revolute joint about a world axis through
// the joint p_j = T_p · motion_j · rest_T_j · 0 (T_p the parent's pose
// transform). With R = Rx(θ3) · Rz(θ2) · Rx(θ1) and M = T_p · motion_j · rest_T_j,
// the axes are (normalised where a clip's motion scales M: uniform scale is exact)
//   θ3: M · x,   θ2: M · Rx(θ3) · z,   θ1: M · Rx(θ3) · Rz(θ2) · x,
// and the column of an effector tip x is (axis × (x − p_j)) · π/180 (per degree)
// when the effector is j or one of its descendants, zero otherwise. Cost:
// O(#bones + #b·depth) besides zeroing J.
//
// Inputs:
//   skeleton  #bones list of bones at the pose where J is wanted
//   b         #b indices of the end-effector bones
// Outputs:
//   J         3·#b × 3·#bones, J(3i+c, 3j+d) = ∂x_{b_i,c} / ∂θ_{j,d}, per degree
// Throws kinema::Error on a parent cycle or an out-of-range parent.
#include <Eigen/Core>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

void analytic_kinematics_jacobian(const Skeleton& skeleton, const Eigen::VectorXi& b,
                                  Eigen::MatrixXd& J);

// What repeated evaluations on one skeleton share, built once so that solvers'
// inner loops allocate nothing: the parents-first order, rest frame inverses,
// and per-bone joint frames of the last pose evaluated.
struct KinematicsWorkspace {
  explicit KinematicsWorkspace(const Skeleton& skeleton);  // throws as above

  std::vector<int> order;                     // #bones, parents first
  std::vector<Eigen::Matrix3d> rest_inverse;  // #bones, rotation of rest_T⁻¹
  std::vector<Eigen::Vector3d> rest_offset;   // #bones, translation of rest_T⁻¹
  std::vector<Eigen::Matrix3d> linear;        // #bones, rotation of T_i
  std::vector<Eigen::Vector3d> translation;   // #bones, translation of T_i
  std::vector<Eigen::Vector3d> joint;         // #bones, p_j
  std::vector<Eigen::Matrix3d> axes;          // #bones, columns: world axes of θ1, θ2, θ3
  std::vector<Eigen::Matrix3d> frame;         // #bones, rotation of T_j · rest_T_j (columns normalised where scaled)
  std::vector<Eigen::Vector3d> tip;           // #bones, tip x_j
  std::vector<char> scaled;  // #bones, 1 where a glTF clip's motion (here or above) scales the frame
};

// The pose fields of a workspace (linear, translation, joint, axes, frame,
// tip) at stacked angles A, in one forward pass.
//
// Inputs:
//   skeleton  #bones list of bones (rest frames, lengths, parents)
//   A         3·#bones stacked angles, degrees
//   work      workspace of this skeleton
// Outputs:
//   work      its pose fields at A
void pose_joint_frames(const Skeleton& skeleton, const Eigen::VectorXd& A,
                       KinematicsWorkspace& work);

// Tips, and optionally the Jacobian, at stacked angles A (instead of the
// skeleton's own), reusing a workspace built from the same skeleton.
//
// Inputs:
//   skeleton  #bones list of bones (rest frames, lengths, parents)
//   A         3·#bones stacked angles, degrees
//   b         #b effector bones
//   work      workspace of this skeleton; its pose fields are overwritten
// Outputs:
//   x         3·#b tips (resized only when its size differs)
//   J         null, or 3·#b × 3·#bones Jacobian as above (resized likewise)
void tips_and_jacobian(const Skeleton& skeleton, const Eigen::VectorXd& A,
                       const Eigen::VectorXi& b, KinematicsWorkspace& work, Eigen::VectorXd& x,
                       Eigen::MatrixXd* J);

}  // namespace kinema

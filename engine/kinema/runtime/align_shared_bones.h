#pragma once
// A start for inverse kinematics with several effectors: the topmost bone
// that moves every effector and can turn (the root, or the first free bone
// below it before the first branch) turned about its joint by the rotation
// that best carries the effectors' tips onto their goal positions (Kabsch's
// least squares, weighted by the position weights), then into its limits.
//
// From rest, a body whose goals face another way must first turn as a whole,
// which a damped descent does slowly and often into a local minimum; this
// turn costs no forward kinematics of its own (figure with feet, 5 effectors
// with orientations, 300 goals from rest: 67 → 55 iterations at the median,
// 69.7% → 81.7% reached in 100).
//
// Inputs:
//   skeleton  #bones list of bones (rest frames, limits)
//   goals     effectors and their goal positions and weights (ik_residual.h)
//   lo, hi    3·#bones limits the result is clamped into (a held bone's close
//             on its start angles, which leaves it where it is)
//   a         3·#bones angles, degrees
//   posed     the joint frames and tips at a (pose_joint_frames)
// Outputs:
//   returns   a with that bone turned; a itself when there is only one
//             effector, no free bone moves them all, a glTF clip scales it,
//             or the weighted tips give no rotation (all position weights 0)
#include <Eigen/Core>

#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/bone.h"
#include "kinema/runtime/ik_residual.h"

namespace kinema {

Eigen::VectorXd align_shared_bones(const Skeleton& skeleton, const IkGoals& goals,
                                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                   const Eigen::VectorXd& a, const KinematicsWorkspace& posed);

}  // namespace kinema

#pragma once
// Linear blend skinning with a dense weight matrix, as in the course (SPEC §1):
// v_j = Σ_i W(j, weight_index_i) · T_i · (v̂_j, 1) over bones with weight_index ≥ 0.
// This is the reference; skin_job.h is the fast path on compact influences.
//
// Inputs:
//   V         #V×3 rest positions
//   skeleton  #bones list of bones (for weight_index)
//   T         #bones pose transforms from forward_kinematics
//   W         #V×#weights weights
// Outputs:
//   U         #V×3 posed positions
#include <Eigen/Core>

#include "kinema/runtime/bone.h"

namespace kinema {

void linear_blend_skinning(const Eigen::MatrixXd& V, const Skeleton& skeleton, const Transforms& T,
                           const Eigen::MatrixXd& W, Eigen::MatrixXd& U);

}  // namespace kinema

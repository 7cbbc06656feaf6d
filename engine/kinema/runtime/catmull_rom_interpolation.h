#pragma once
// Non-uniform Catmull-Rom interpolation in cubic Hermite form (SPEC §2).
//
// Inputs:
//   keyframes  #keys (t, value) pairs sorted by strictly increasing t, #keys ≥ 1
//   t          query time
// Outputs:
//   returns    the value at t: tangents m_k = (p_{k+1} − p_{k−1}) / (t_{k+1} − t_{k−1}),
//              one-sided at the ends; clamped to the end keys outside [t_0, t_last]
#include "kinema/runtime/keyframes.h"

namespace kinema {

Eigen::Vector3d catmull_rom_interpolation(const std::vector<Keyframe>& keyframes, double t);

// Piecewise-linear and piecewise-constant (hold the earlier key) alternatives,
// with the same clamping.
Eigen::Vector3d linear_interpolation(const std::vector<Keyframe>& keyframes, double t);
Eigen::Vector3d step_interpolation(const std::vector<Keyframe>& keyframes, double t);

}  // namespace kinema

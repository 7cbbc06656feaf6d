#pragma once
// Relative rotation of a bone in its canonical frame (SPEC §1).
//
// Inputs:
//   xzx  (θ1, θ2, θ3) twist-bend-twist angles in degrees
// Outputs:
//   returns  R = Rx(θ3) · Rz(θ2) · Rx(θ1) as an affine map (no translation)
#include <Eigen/Geometry>

namespace kinema {

Eigen::Affine3d euler_angles_to_transform(const Eigen::Vector3d& xzx);

}  // namespace kinema

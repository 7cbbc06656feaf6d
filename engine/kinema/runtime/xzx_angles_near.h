#pragma once
// The twist-bend-twist angles of a rotation that lie nearest given angles.
//
// A rotation has many angle triples: R(θ0, θ1, θ2) = Rx(θ2)·Rz(θ1)·Rx(θ0)
// (euler_angles_to_transform) equals R(θ0 + 180, −θ1, θ2 + 180), and each angle
// may take any multiple of 360 more. At a bend of 0 (or 180) only the sum (or
// difference) of the twists is fixed. Choosing the triple nearest the angles
// of the time before makes sampled curves continuous, as Blender's Euler
// filter does for its Euler curves; at the singular bend the first twist is
// kept.
#include <Eigen/Core>

namespace kinema {

// Inputs:
//   R     a rotation matrix
//   near  angles in degrees, (twist, bend, twist)
// Outputs:
//   returns  angles in degrees with euler_angles_to_transform(angles) = R,
//            of all such triples the one nearest `near` (Euclidean, in degrees)
Eigen::Vector3d xzx_angles_near(const Eigen::Matrix3d& R, const Eigen::Vector3d& near);

}  // namespace kinema

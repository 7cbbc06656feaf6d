#pragma once
// Unit dual quaternions for dual quaternion skinning (Kavan et al. 2008).
//
// A rigid map x -> R·x + t is the pair (real, dual) with real = q(R) and
// dual = ½·(0, t)·real. Bones with scale or shear (glTF allows them) have no
// dual quaternion: the rotation is taken from the polar decomposition of the
// linear part (the orthonormal matrix nearest to it) and the translation is
// kept, so DQS moves such a bone's vertices rigidly and ignores its scale.
#include <Eigen/Geometry>

namespace kinema {

struct DualQuaternion {
  Eigen::Quaterniond real = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dual = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);
};

// Inputs:
//   T   an affine map; its linear part must be invertible
// Outputs:
//   returns the unit dual quaternion of T's rotation (polar part) and translation
DualQuaternion dual_quaternion_from_transform(const Eigen::Affine3d& T);

// Inputs:
//   Q   a dual quaternion with a non-zero real part (need not be unit: it is
//       normalised first, as DQS does after blending)
// Outputs:
//   returns the rigid map it stands for
Eigen::Isometry3d transform_from_dual_quaternion(const DualQuaternion& Q);

}  // namespace kinema

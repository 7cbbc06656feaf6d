#include "kinema/runtime/dual_quaternion.h"

#include <Eigen/SVD>

namespace kinema {

namespace {

// The orthonormal matrix nearest to L (polar decomposition), a rotation.
// Matrices orthonormal to float precision (a palette's rotations) skip the SVD.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& L) {
  if ((L.transpose() * L - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-5 &&
      L.determinant() > 0.0)
    return L;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(L, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  // A mirrored bone has no rotation as its polar part; flipping the axis of the
  // smallest singular value gives the nearest proper rotation.
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * svd.matrixV().transpose();
}

}  // namespace

DualQuaternion dual_quaternion_from_transform(const Eigen::Affine3d& T) {
  DualQuaternion Q;
  Q.real = Eigen::Quaterniond(nearest_rotation(T.linear())).normalized();
  const Eigen::Vector3d t = T.translation();
  Q.dual = Eigen::Quaterniond(0.0, 0.5 * t.x(), 0.5 * t.y(), 0.5 * t.z()) * Q.real;
  return Q;
}

Eigen::Isometry3d transform_from_dual_quaternion(const DualQuaternion& Q) {
  const double norm = Q.real.norm();
  const Eigen::Quaterniond real(Q.real.coeffs() / norm), dual(Q.dual.coeffs() / norm);
  const Eigen::Quaterniond t = dual * real.conjugate();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = real.toRotationMatrix();
  T.translation() = 2.0 * t.vec();
  return T;
}

}  // namespace kinema

// Dual quaternions of rigid and scaled bones.
#include "kinema/runtime/dual_quaternion.h"

#include <gtest/gtest.h>

namespace kinema {
namespace {

TEST(DualQuaternion, RoundTripsARigidTransform) {
  Eigen::Affine3d T(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, -0.5).normalized()));
  T.translation() = Eigen::Vector3d(0.3, -4, 2);
  const Eigen::Isometry3d back = transform_from_dual_quaternion(dual_quaternion_from_transform(T));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-2, 5, 3)})
    EXPECT_LT((back * p - T * p).norm(), 1e-12);
}

TEST(DualQuaternion, IsUnitWithDualOrthogonalToReal) {
  Eigen::Affine3d T(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()));
  T.translation() = Eigen::Vector3d(7, 8, 9);
  const DualQuaternion Q = dual_quaternion_from_transform(T);
  EXPECT_NEAR(Q.real.norm(), 1.0, 1e-12);
  EXPECT_NEAR(Q.real.dot(Q.dual), 0.0, 1e-12);
}

TEST(DualQuaternion, KeepsTheRotationAndTranslationOfAScaledBone) {
  // T = translate(t) · R · diag(2, 3, 0.5): the polar rotation is R.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = R * Eigen::Vector3d(2, 3, 0.5).asDiagonal();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  const Eigen::Isometry3d back = transform_from_dual_quaternion(dual_quaternion_from_transform(T));
  EXPECT_LT((back.linear() - R).norm(), 1e-9);
  EXPECT_LT((back.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(DualQuaternion, NormalisesABlendBeforeConverting) {
  Eigen::Affine3d T(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  T.translation() = Eigen::Vector3d(-1, 0, 2);
  DualQuaternion Q = dual_quaternion_from_transform(T);
  Q.real.coeffs() *= 3.0;
  Q.dual.coeffs() *= 3.0;
  const Eigen::Isometry3d back = transform_from_dual_quaternion(Q);
  EXPECT_LT((back.matrix() - T.matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace kinema

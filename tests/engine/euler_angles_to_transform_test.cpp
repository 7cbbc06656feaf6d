// Hand-derived rotations for R = Rx(θ3) · Rz(θ2) · Rx(θ1) (SPEC §1), angles in degrees.
#include "kinema/runtime/euler_angles_to_transform.h"

#include <gtest/gtest.h>

#include <cmath>

using kinema::euler_angles_to_transform;

namespace {

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), 1e-12) << "actual " << actual.transpose() << ", expected "
                                               << expected.transpose();
}

}  // namespace

TEST(EulerAnglesToTransform, ZeroAnglesAreTheIdentity) {
  EXPECT_TRUE(euler_angles_to_transform(Eigen::Vector3d::Zero()).matrix().isIdentity(0.0));
}

TEST(EulerAnglesToTransform, FirstTwistRotatesAboutXRightHanded) {
  // Rx(90°) takes +y to +z and leaves the bone axis +x fixed.
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(90, 0, 0));
  expect_near(R * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
  expect_near(R * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0));
}

TEST(EulerAnglesToTransform, LastTwistAloneAlsoRotatesAboutX) {
  // Rx(θ3) with θ1 = θ2 = 0: 30° about x takes +y to (0, cos 30°, sin 30°).
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(0, 0, 30));
  expect_near(R * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, std::sqrt(3.0) / 2, 0.5));
}

TEST(EulerAnglesToTransform, BendRotatesAboutZ) {
  // Rz(90°) takes the bone axis +x to +y and leaves +z fixed.
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(0, 90, 0));
  expect_near(R * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
  expect_near(R * Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1));
}

TEST(EulerAnglesToTransform, AppliesFirstTwistThenBendThenLastTwist) {
  // θ1 = 90, θ2 = 90, θ3 = 0 on +y: Rx(90) gives +z, Rz(90) keeps +z.
  // The reverse order (bend first) would give Rz(90)·(0,1,0) = (−1,0,0), then Rx keeps it.
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(90, 90, 0));
  expect_near(R * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
}

TEST(EulerAnglesToTransform, ComposesThreeGeneralAnglesAsRxRzRx) {
  // θ = (30, 45, 60) on +y, by hand:
  //   Rx(30):  (0, √3/2, 1/2)
  //   Rz(45):  (−√6/4, √6/4, 1/2)
  //   Rx(60):  (−√6/4, √6/8 − √3/4, 3√2/8 + 1/4)
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(30, 45, 60));
  const double r2 = std::sqrt(2.0), r3 = std::sqrt(3.0), r6 = std::sqrt(6.0);
  expect_near(R * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-r6 / 4, r6 / 8 - r3 / 4, 3 * r2 / 8 + 0.25));
}

TEST(EulerAnglesToTransform, HasNoTranslationAndIsARotation) {
  const Eigen::Affine3d R = euler_angles_to_transform(Eigen::Vector3d(-17, 123, 250));
  EXPECT_EQ(R.translation(), Eigen::Vector3d::Zero());
  EXPECT_TRUE((R.linear() * R.linear().transpose()).isIdentity(1e-12));
  EXPECT_NEAR(R.linear().determinant(), 1.0, 1e-12);
}

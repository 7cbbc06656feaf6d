// Forward kinematics (SPEC §1) on small chains whose poses are worked out by hand.
#include "kinema/runtime/forward_kinematics.h"

#include <gtest/gtest.h>

#include "kinema/runtime/error.h"

using namespace kinema;

namespace {

// Two unit bones along +x: bone 0 from the origin, bone 1 from (1, 0, 0).
Skeleton straight_chain() {
  Skeleton s(2);
  s[0].length = 1;
  s[1].parent = 0;
  s[1].length = 1;
  s[1].rest_T = Eigen::Translation3d(1, 0, 0);
  return s;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), 1e-12) << "actual " << actual.transpose() << ", expected "
                                               << expected.transpose();
}

}  // namespace

TEST(ForwardKinematics, RestPoseGivesIdentityTransforms) {
  Transforms T;
  forward_kinematics(straight_chain(), T);
  ASSERT_EQ(T.size(), 2u);
  EXPECT_TRUE(T[0].matrix().isIdentity(1e-15));
  EXPECT_TRUE(T[1].matrix().isIdentity(1e-15));
}

TEST(ForwardKinematics, BendingTheChildRotatesAboutItsOwnJoint) {
  // T_1 = rest_T_1 · Rz(90) · rest_T_1⁻¹ turns about the joint at (1, 0, 0):
  // (2, 0, 0) goes to (1, 1, 0); the joint itself stays.
  Skeleton s = straight_chain();
  s[1].xzx = Eigen::Vector3d(0, 90, 0);
  Transforms T;
  forward_kinematics(s, T);
  expect_near(T[1] * Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(1, 1, 0));
  expect_near(T[1] * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(T[0].matrix().isIdentity(1e-15));
}

TEST(ForwardKinematics, ParentPoseCarriesTheChild) {
  // Both bent 90°: bone 0 turns everything about the origin, so the child's
  // joint moves to (0, 1, 0) and its tip (2, 0, 0) goes to (1,1,0) then to (−1, 1, 0).
  Skeleton s = straight_chain();
  s[0].xzx = Eigen::Vector3d(0, 90, 0);
  s[1].xzx = Eigen::Vector3d(0, 90, 0);
  Transforms T;
  forward_kinematics(s, T);
  expect_near(T[1] * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
  expect_near(T[1] * Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(-1, 1, 0));
}

TEST(ForwardKinematics, TwistUsesTheBoneFrameNotTheWorldX) {
  // A rest bone pointing along +y (rest_T = Rz(90)): twisting it 90° turns
  // about world +y, not world +x.
  Skeleton s(1);
  s[0].length = 1;
  s[0].rest_T = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  s[0].xzx = Eigen::Vector3d(90, 0, 0);
  Transforms T;
  forward_kinematics(s, T);
  // rest_T⁻¹ maps world +x to canonical −y; Rx(90) maps −y to −z; rest_T keeps z.
  expect_near(T[0] * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1));
  expect_near(T[0] * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 0));
}

TEST(ForwardKinematics, ParentsListedAfterChildrenGiveTheSamePose) {
  // The same chain as ParentPoseCarriesTheChild, listed child first.
  Skeleton s(2);
  s[0].parent = 1;
  s[0].length = 1;
  s[0].rest_T = Eigen::Translation3d(1, 0, 0);
  s[0].xzx = Eigen::Vector3d(0, 90, 0);
  s[1].length = 1;
  s[1].xzx = Eigen::Vector3d(0, 90, 0);
  Transforms T;
  forward_kinematics(s, T);
  expect_near(T[0] * Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(-1, 1, 0));
  expect_near(T[1] * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
}

TEST(ForwardKinematics, RejectsParentCycle) {
  Skeleton s = straight_chain();
  s[0].parent = 1;
  Transforms T;
  EXPECT_THROW(forward_kinematics(s, T), Error);
}

TEST(ForwardKinematics, RejectsOutOfRangeParent) {
  Skeleton s = straight_chain();
  s[1].parent = 2;
  Transforms T;
  EXPECT_THROW(forward_kinematics(s, T), Error);
}

TEST(ForwardKinematics, EmptySkeletonGivesNoTransforms) {
  Transforms T(3);
  forward_kinematics(Skeleton{}, T);
  EXPECT_TRUE(T.empty());
}

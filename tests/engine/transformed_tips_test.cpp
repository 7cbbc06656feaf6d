// Tips x_i = T_i · rest_T_i · (length, 0, 0) (SPEC §1), checked by hand.
#include "kinema/runtime/transformed_tips.h"

#include <gtest/gtest.h>

#include "kinema/runtime/forward_kinematics.h"

using namespace kinema;

namespace {

// Bone 0: length 2 along +x from the origin. Bone 1: length 1 from (2, 0, 0), pointing +y.
Skeleton bent_rest_chain() {
  Skeleton s(2);
  s[0].length = 2;
  s[1].parent = 0;
  s[1].length = 1;
  s[1].rest_T = Eigen::Translation3d(2, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  return s;
}

Eigen::Vector3d tip(const Eigen::VectorXd& tips, int k) { return tips.segment<3>(3 * k); }

}  // namespace

TEST(TransformedTips, RestTipIsTheRestFrameTimesLength) {
  const Skeleton s = bent_rest_chain();
  EXPECT_LT((rest_tip(s[0]) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((rest_tip(s[1]) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-15);
}

TEST(TransformedTips, RestPoseGivesRestTips) {
  const Eigen::VectorXd tips = transformed_tips(bent_rest_chain(), Eigen::Vector2i(0, 1));
  ASSERT_EQ(tips.size(), 6);
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((tip(tips, 1) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
}

TEST(TransformedTips, RootBendSwingsBothTips) {
  // Bending the root 90° about z: (2,0,0) -> (0,2,0) and (2,1,0) -> (−1,2,0).
  Skeleton s = bent_rest_chain();
  s[0].xzx = Eigen::Vector3d(0, 90, 0);
  const Eigen::VectorXd tips = transformed_tips(s, Eigen::Vector2i(0, 1));
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(0, 2, 0)).norm(), 1e-12);
  EXPECT_LT((tip(tips, 1) - Eigen::Vector3d(-1, 2, 0)).norm(), 1e-12);
}

TEST(TransformedTips, TwistDoesNotMoveABonesOwnTip) {
  Skeleton s = bent_rest_chain();
  s[1].xzx = Eigen::Vector3d(70, 0, -25);
  const Eigen::VectorXd tips = transformed_tips(s, Eigen::VectorXi::Constant(1, 1));
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
}

TEST(TransformedTips, ChildBendTurnsItsTipAboutItsJoint) {
  // Bone 1 points +y; a bend of −90° about its canonical z (world z) turns it to +x.
  Skeleton s = bent_rest_chain();
  s[1].xzx = Eigen::Vector3d(0, -90, 0);
  const Eigen::VectorXd tips = transformed_tips(s, Eigen::VectorXi::Constant(1, 1));
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(3, 0, 0)).norm(), 1e-12);
}

TEST(TransformedTips, ReturnsTipsInTheRequestedOrderWithRepeats) {
  Skeleton s = bent_rest_chain();
  const Eigen::VectorXd tips = transformed_tips(s, Eigen::Vector3i(1, 0, 1));
  ASSERT_EQ(tips.size(), 9);
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
  EXPECT_LT((tip(tips, 1) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((tip(tips, 2) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
}

TEST(TransformedTips, GivenTransformsAreUsedAsIs) {
  // A pure translation as bone 0's pose moves its tip by that translation.
  const Skeleton s = bent_rest_chain();
  const Transforms T = {Eigen::Affine3d(Eigen::Translation3d(0, 0, 5)), Eigen::Affine3d::Identity()};
  const Eigen::VectorXd tips = transformed_tips(s, T, Eigen::Vector2i(0, 1));
  EXPECT_LT((tip(tips, 0) - Eigen::Vector3d(2, 0, 5)).norm(), 1e-12);
  EXPECT_LT((tip(tips, 1) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
}

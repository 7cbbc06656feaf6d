// Dense linear blend skinning (SPEC §1) on vertices placed by hand.
#include "kinema/runtime/linear_blend_skinning.h"

#include <gtest/gtest.h>

#include "kinema/runtime/forward_kinematics.h"

using namespace kinema;

namespace {

// Two unit bones on +x; bone 1 (from (1,0,0)) bent 90° about z.
Skeleton bent_chain() {
  Skeleton s(2);
  s[0].length = 1;
  s[0].weight_index = 0;
  s[1].parent = 0;
  s[1].length = 1;
  s[1].weight_index = 1;
  s[1].rest_T = Eigen::Translation3d(1, 0, 0);
  s[1].xzx = Eigen::Vector3d(0, 90, 0);
  return s;
}

Eigen::MatrixXd skin(const Skeleton& s, const Eigen::MatrixXd& V, const Eigen::MatrixXd& W) {
  Transforms T;
  forward_kinematics(s, T);
  Eigen::MatrixXd U;
  linear_blend_skinning(V, s, T, W, U);
  return U;
}

}  // namespace

TEST(LinearBlendSkinning, FullWeightFollowsOneBone) {
  // (1.5, 0, 0) rides bone 1, turned 90° about (1, 0, 0): (1, 0.5, 0).
  Eigen::MatrixXd V(2, 3), W(2, 2);
  V << 1.5, 0, 0, 0.5, 0, 0;
  W << 0, 1, 1, 0;
  const Eigen::MatrixXd U = skin(bent_chain(), V, W);
  EXPECT_LT((U.row(0) - Eigen::RowVector3d(1, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((U.row(1) - Eigen::RowVector3d(0.5, 0, 0)).norm(), 1e-12);
}

TEST(LinearBlendSkinning, HalfAndHalfAveragesTheTwoBonesPositions) {
  // Bone 0 keeps (1.5, 0, 0); bone 1 takes it to (1, 0.5, 0); the blend is the midpoint.
  Eigen::MatrixXd V(1, 3), W(1, 2);
  V << 1.5, 0, 0;
  W << 0.5, 0.5;
  EXPECT_LT((skin(bent_chain(), V, W).row(0) - Eigen::RowVector3d(1.25, 0.25, 0)).norm(), 1e-12);
}

TEST(LinearBlendSkinning, ReadsTheBonesWeightColumn) {
  // Swapping the columns and the weight indices together changes nothing.
  Skeleton s = bent_chain();
  s[0].weight_index = 1;
  s[1].weight_index = 0;
  Eigen::MatrixXd V(1, 3), W(1, 2);
  V << 1.5, 0, 0;
  W << 1, 0;
  EXPECT_LT((skin(s, V, W).row(0) - Eigen::RowVector3d(1, 0.5, 0)).norm(), 1e-12);
}

TEST(LinearBlendSkinning, SkipsBonesWithoutAWeightColumn) {
  // Bone 1 has no column; only bone 0's (identity) contribution counts.
  Skeleton s = bent_chain();
  s[1].weight_index = -1;
  Eigen::MatrixXd V(1, 3), W(1, 1);
  V << 1.5, 0, 0;
  W << 1;
  EXPECT_LT((skin(s, V, W).row(0) - Eigen::RowVector3d(1.5, 0, 0)).norm(), 1e-12);
}

TEST(LinearBlendSkinning, DoesNotRenormaliseWeights) {
  // The course's formula is a plain weighted sum: weights 0.5 + 0 leave half the position.
  Eigen::MatrixXd V(1, 3), W(1, 2);
  V << 0.5, 0, 0;
  W << 0.5, 0;
  EXPECT_LT((skin(bent_chain(), V, W).row(0) - Eigen::RowVector3d(0.25, 0, 0)).norm(), 1e-12);
}

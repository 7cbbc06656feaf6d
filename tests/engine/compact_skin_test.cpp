// Building compact fixed-stride influences from dense and per-vertex weights.
#include "kinema/runtime/compact_skin.h"

#include <gtest/gtest.h>

using namespace kinema;

namespace {

// n bones, bone i reading column i.
Skeleton bones(int n) {
  Skeleton s(n);
  for (int i = 0; i < n; ++i) s[i].weight_index = i;
  return s;
}

float weight_of(const CompactSkin& skin, size_t vertex, int bone) {
  float w = 0;
  for (int k = 0; k < skin.influences; ++k)
    if (skin.bones[vertex * skin.influences + k] == bone) w += skin.weights[vertex * skin.influences + k];
  return w;
}

float weight_sum(const CompactSkin& skin, size_t vertex) {
  float w = 0;
  for (int k = 0; k < skin.influences; ++k) w += skin.weights[vertex * skin.influences + k];
  return w;
}

}  // namespace

TEST(CompactSkin, KeepsTheEightHeaviestOfTenInfluences) {
  // Weights 1..10 (sum 55): the two lightest, bones 0 and 1, are dropped and
  // the rest renormalised by their sum 52.
  Eigen::MatrixXd W(1, 10);
  for (int i = 0; i < 10; ++i) W(0, i) = (i + 1) / 55.0;
  CompactSkin skin;
  build_compact_skin(bones(10), W, 8, skin);
  ASSERT_EQ(skin.influences, 8);
  EXPECT_EQ(weight_of(skin, 0, 0), 0.0f);
  EXPECT_EQ(weight_of(skin, 0, 1), 0.0f);
  for (int i = 2; i < 10; ++i) EXPECT_NEAR(weight_of(skin, 0, i), (i + 1) / 52.0, 1e-6) << "bone " << i;
}

TEST(CompactSkin, UsesAsManySlotsAsTheBusiestVertexNeeds) {
  Eigen::MatrixXd W(3, 4);
  W << 1, 0, 0, 0,  //
      0.5, 0.5, 0, 0,  //
      0.2, 0.3, 0.5, 0;
  CompactSkin skin;
  build_compact_skin(bones(4), W, 8, skin);
  EXPECT_EQ(skin.influences, 3);
  EXPECT_EQ(skin.vertex_count(), 3u);
  // Vertex 0's unused slots hold weight 0 on bone 0.
  EXPECT_EQ(skin.weights[1], 0.0f);
  EXPECT_EQ(skin.bones[1], 0);
  EXPECT_EQ(skin.weights[2], 0.0f);
}

TEST(CompactSkin, PrunesWeightsNegligibleNextToTheLargest) {
  // 1e-6 is under 1e-4 of 0.6; it is dropped, so the vertex needs two slots.
  Eigen::MatrixXd W(1, 3);
  W << 0.6, 0.4 - 1e-6, 1e-6;
  CompactSkin skin;
  build_compact_skin(bones(3), W, 8, skin);
  EXPECT_EQ(skin.influences, 2);
  EXPECT_EQ(weight_of(skin, 0, 2), 0.0f);
}

TEST(CompactSkin, RenormalisesAndCountsVerticesOffByMoreThanOneThousandth) {
  // Sums 2.0 (off), 1.0005 (within 1e-3), 0.5 (off).
  Eigen::MatrixXd W(3, 2);
  W << 1.5, 0.5,  //
      0.5, 0.5005,  //
      0.25, 0.25;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), W, 8, skin), 2);
  for (size_t j = 0; j < 3; ++j) EXPECT_NEAR(weight_sum(skin, j), 1.0f, 1e-6f) << "vertex " << j;
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.75f, 1e-6f);
}

TEST(CompactSkin, GivesUnweightedVerticesTheIdentitySlot) {
  Eigen::MatrixXd W(2, 2);
  W << 0, 0,  //
      0.3, 0.7;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), W, 8, skin), 1);
  EXPECT_EQ(skin.bones[0], 2);  // == #bones: the palette's trailing identity
  EXPECT_EQ(skin.weights[0], 1.0f);
  EXPECT_EQ(skin.weights[1], 0.0f);
}

TEST(CompactSkin, IgnoresBonesWithoutAWeightColumn) {
  // Bone 1 has no column; bone 2 reads column 1.
  Skeleton s = bones(3);
  s[1].weight_index = -1;
  s[2].weight_index = 1;
  Eigen::MatrixXd W(1, 2);
  W << 0.25, 0.75;
  CompactSkin skin;
  build_compact_skin(s, W, 8, skin);
  EXPECT_EQ(weight_of(skin, 0, 1), 0.0f);
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.75f, 1e-6f);
}

TEST(CompactSkin, HonoursASmallerInfluenceLimit) {
  Eigen::MatrixXd W(1, 3);
  W << 0.5, 0.2, 0.3;
  CompactSkin skin;
  build_compact_skin(bones(3), W, 2, skin);
  ASSERT_EQ(skin.influences, 2);
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.625f, 1e-6f);  // 0.5 / 0.8
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.375f, 1e-6f);
}

TEST(CompactSkinFromLists, SumsAJointListedTwice) {
  CompactSkin skin;
  build_compact_skin(3, {{1, 2, 1}}, {{0.25, 0.5, 0.25}}, 4, skin);
  ASSERT_EQ(skin.influences, 2);
  EXPECT_NEAR(weight_of(skin, 0, 1), 0.5f, 1e-6f);
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.5f, 1e-6f);
}

TEST(CompactSkinFromLists, GivesAllZeroVerticesTheIdentitySlot) {
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(5, {{0, 1}, {3}}, {{0, 0}, {1}}, 4, skin), 1);
  EXPECT_EQ(skin.bones[0], 5);
  EXPECT_EQ(skin.weights[0], 1.0f);
  EXPECT_EQ(skin.bones[1], 3);
}

TEST(CompactSkinFromLists, RenormalisesOldExportsWeights) {
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(2, {{0, 1}}, {{0.2, 0.2}}, 4, skin), 1);
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(weight_of(skin, 0, 1), 0.5f, 1e-6f);
}

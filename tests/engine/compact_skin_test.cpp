// Building compact fixed-stride influences from dense and per-vertex weights,
// and the bound that decides which weights may be dropped.
#include "kinema/runtime/compact_skin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/skin_job.h"

using namespace kinema;

namespace {

// n root bones with joints at the origin, bone i reading column i.
Skeleton bones(int n) {
  Skeleton s(n);
  for (int i = 0; i < n; ++i) s[i].weight_index = i;
  return s;
}

// #V rest positions at (1, 0, 0), (2, 0, 0), ...: a model of size #V − 1.
Eigen::MatrixXd line(int vertices) {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(vertices, 3);
  for (int j = 0; j < vertices; ++j) V(j, 0) = j + 1;
  return V;
}

float weight_of(const CompactSkin& skin, size_t vertex, int bone) {
  float w = 0;
  for (int k = 0; k < skin.influences; ++k)
    if (skin.bones()[vertex * skin.influences + k] == bone) w += skin.weights[vertex * skin.influences + k];
  return w;
}

float weight_sum(const CompactSkin& skin, size_t vertex) {
  float w = 0;
  for (int k = 0; k < skin.influences; ++k) w += skin.weights[vertex * skin.influences + k];
  return w;
}

// Two bones along +x: bone 0's joint at the origin, bone 1's at (1, 0, 0).
Skeleton two_bone_chain() {
  Skeleton s = bones(2);
  s[1].parent = 0;
  s[1].rest_T.translation() = Eigen::Vector3d(1, 0, 0);
  return s;
}

}  // namespace

TEST(CompactSkin, KeepsTheEightHeaviestOfTenInfluencesWhenCappedAtEight) {
  // Weights 1..10 (sum 55): the two lightest, bones 0 and 1, are dropped and
  // the rest renormalised by their sum 52; the bound says what that cost.
  Eigen::MatrixXd W(1, 10);
  for (int i = 0; i < 10; ++i) W(0, i) = (i + 1) / 55.0;
  CompactSkin skin;
  build_compact_skin(bones(10), line(1), W, 8, skin);
  ASSERT_EQ(skin.influences, 8);
  EXPECT_EQ(weight_of(skin, 0, 0), 0.0f);
  EXPECT_EQ(weight_of(skin, 0, 1), 0.0f);
  for (int i = 2; i < 10; ++i) EXPECT_NEAR(weight_of(skin, 0, i), (i + 1) / 52.0, 1e-6) << "bone " << i;
  // Root bones rotating about the origin, vertex at distance 1: |T_k v − T_j v| ≤ 2 + 2,
  // and the kept weights sum to 1 after renormalising: (1 + 2)/55 · 4.
  EXPECT_NEAR(skin.dropped_bound, 3.0 / 55.0 * 4.0, 1e-12);
  EXPECT_EQ(skin.source_influences, 10);
}

TEST(CompactSkin, UsesAsManySlotsAsTheBusiestVertexNeeds) {
  Eigen::MatrixXd W(3, 4);
  W << 1, 0, 0, 0,  //
      0.5, 0.5, 0, 0,  //
      0.2, 0.3, 0.5, 0;
  CompactSkin skin;
  build_compact_skin(bones(4), line(3), W, kMaxInfluences, skin);
  EXPECT_EQ(skin.influences, 3);
  EXPECT_EQ(skin.vertex_count(), 3u);
  // Vertex 0's unused slots hold weight 0 on bone 0.
  EXPECT_EQ(skin.weights[1], 0.0f);
  EXPECT_EQ(skin.bones()[1], 0);
  EXPECT_EQ(skin.weights[2], 0.0f);
  EXPECT_EQ(skin.dropped_bound, 0.0);
}

TEST(CompactSkin, KeepsEighteenDenseWeightsWithSmallNegativesPaddedToTwentyFour) {
  // A bounded-biharmonic-like row: 18 non-zero weights, two of them small
  // negatives, summing to 1. Every one moves the vertex by more than 1e-7 of
  // the size, so all stay, in a stride of 24.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2, 18);
  for (int i = 0; i < 18; ++i) W(0, i) = 1.0 / 18.0;
  W(0, 3) -= 1.0 / 18.0 + 5e-5;
  W(0, 9) -= 1.0 / 18.0 + 6.5e-8;
  W(0, 0) += 2.0 / 18.0 + 5e-5 + 6.5e-8;
  W(1, 0) = 1.0;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(18), line(2), W, kMaxInfluences, skin), 0);
  EXPECT_EQ(skin.influences, 24);
  EXPECT_EQ(skin.source_influences, 18);
  EXPECT_EQ(skin.negative_weights, 2u);
  EXPECT_NEAR(skin.smallest_weight, -5e-5, 1e-15);
  EXPECT_EQ(skin.dropped_bound, 0.0);
  EXPECT_NEAR(weight_of(skin, 0, 3), -5e-5f, 1e-12f);
  EXPECT_NEAR(weight_of(skin, 0, 9), -6.5e-8f, 1e-14f);
  EXPECT_NEAR(weight_sum(skin, 0), 1.0f, 1e-6f);
}

TEST(CompactSkin, DropsAWeightOnlyWhereItsMotionBoundIsUnderATenMillionthOfTheSize) {
  // Vertices at x = 0 and x = 10: size 10, tolerance 1e-6. Vertex 0 is 1 from
  // bone 1's joint, the only joint between the two bones: dropping weight w
  // on bone 1 moves it by at most w · 2 · 1. So 4e-7 (bound 8e-7) goes,
  // 6e-7 (bound 1.2e-6) stays.
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(3, 3);
  V(1, 0) = 10.0;
  Eigen::MatrixXd W(3, 2);
  W << 1 - 4e-7, 4e-7,  //
      0.5, 0.5,  //
      1 - 6e-7, 6e-7;
  CompactSkin skin;
  build_compact_skin(two_bone_chain(), V, W, kMaxInfluences, skin);
  EXPECT_EQ(weight_of(skin, 0, 1), 0.0f);
  EXPECT_EQ(weight_of(skin, 0, 0), 1.0f);
  EXPECT_NEAR(weight_of(skin, 2, 1), 6e-7f, 1e-13f);
  EXPECT_NEAR(skin.dropped_bound, 8e-7, 1e-15);
}

TEST(CompactSkin, KeepsATinyWeightOnADistantJoint) {
  // 5e-5 of a joint 100 away from the vertex (the glTF case): far above the
  // tolerance, where a rule relative to the largest weight would drop it.
  Skeleton s = two_bone_chain();
  s[1].rest_T.translation() = Eigen::Vector3d(100, 0, 0);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(2, 3);
  V(1, 0) = 1.0;
  Eigen::MatrixXd W(2, 2);
  W << 1 - 5e-5, 5e-5,  //
      1, 0;
  CompactSkin skin;
  build_compact_skin(s, V, W, kMaxInfluences, skin);
  EXPECT_NEAR(weight_of(skin, 0, 1), 5e-5f, 1e-12f);
}

TEST(CompactSkin, DroppedWeightsMoveNoVertexFurtherThanTheBound) {
  // A five-bone chain, five weights per vertex (some negative) capped to
  // three, random bends: the compact LBS (in double, from the compact
  // weights) stays within the bound of the dense LBS. The cap makes the bound
  // large next to the float storage of the kept weights.
  Skeleton s = bones(5);
  for (int i = 1; i < 5; ++i) {
    s[i].parent = i - 1;
    s[i].rest_T.translation() = Eigen::Vector3d(i, 0, 0);
  }
  std::mt19937 random(5u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int vertices = 200;
  Eigen::MatrixXd V(vertices, 3), W(vertices, 5);
  for (int j = 0; j < vertices; ++j) {
    V.row(j) << 4.0 * unit(random), unit(random) - 0.5, unit(random) - 0.5;
    for (int i = 0; i < 5; ++i) W(j, i) = std::pow(10.0, -4.0 * unit(random)) * (unit(random) < 0.1 ? -0.1 : 1.0);
    W.row(j) /= W.row(j).sum();
  }
  CompactSkin skin;
  build_compact_skin(s, V, W, 3, skin);
  ASSERT_GT(skin.dropped_bound, 1e-4);
  for (int trial = 0; trial < 20; ++trial) {
    Skeleton posed = s;
    for (Bone& bone : posed) bone.xzx = Eigen::Vector3d(360 * unit(random), 360 * unit(random), 360 * unit(random));
    Transforms T;
    forward_kinematics(posed, T);
    Eigen::MatrixXd exact, compact, normals;
    linear_blend_skinning(V, posed, T, W, exact);
    skin_reference(SkinningMethod::Lbs, skin, V, Eigen::MatrixXd(0, 3), T, compact, normals);
    EXPECT_LE((exact - compact).rowwise().norm().maxCoeff(), skin.dropped_bound * (1 + 1e-6)) << "trial " << trial;
  }
}

TEST(CompactSkin, RenormalisesAndCountsVerticesOffByMoreThanOneThousandth) {
  // Sums 2.0 (off), 1.0005 (within 1e-3), 0.5 (off).
  Eigen::MatrixXd W(3, 2);
  W << 1.5, 0.5,  //
      0.5, 0.5005,  //
      0.25, 0.25;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), line(3), W, kMaxInfluences, skin), 2);
  for (size_t j = 0; j < 3; ++j) EXPECT_NEAR(weight_sum(skin, j), 1.0f, 1e-6f) << "vertex " << j;
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.75f, 1e-6f);
}

TEST(CompactSkin, GivesUnweightedVerticesTheIdentitySlot) {
  Eigen::MatrixXd W(2, 2);
  W << 0, 0,  //
      0.3, 0.7;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), line(2), W, kMaxInfluences, skin), 1);
  EXPECT_EQ(skin.bones()[0], 2);  // == #bones: the palette's trailing identity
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
  build_compact_skin(s, line(1), W, kMaxInfluences, skin);
  EXPECT_EQ(weight_of(skin, 0, 1), 0.0f);
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.75f, 1e-6f);
}

TEST(CompactSkin, HonoursASmallerInfluenceLimit) {
  Eigen::MatrixXd W(1, 3);
  W << 0.5, 0.2, 0.3;
  CompactSkin skin;
  build_compact_skin(bones(3), line(1), W, 2, skin);
  ASSERT_EQ(skin.influences, 2);
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.625f, 1e-6f);  // 0.5 / 0.8
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.375f, 1e-6f);
}

TEST(CompactSkin, PadsInfluenceCountsToTheKernelsStrides) {
  EXPECT_EQ(compact_influence_stride(4), 4);
  EXPECT_EQ(compact_influence_stride(9), 12);
  EXPECT_EQ(compact_influence_stride(16), 16);
  EXPECT_EQ(compact_influence_stride(17), 24);
  EXPECT_EQ(compact_influence_stride(25), 32);
}

TEST(CompactSkinFromLists, SumsAJointListedTwice) {
  CompactSkin skin;
  build_compact_skin(bones(3), line(1), {{1, 2, 1}}, {{0.25, 0.5, 0.25}}, 4, skin);
  ASSERT_EQ(skin.influences, 2);
  EXPECT_NEAR(weight_of(skin, 0, 1), 0.5f, 1e-6f);
  EXPECT_NEAR(weight_of(skin, 0, 2), 0.5f, 1e-6f);
}

TEST(CompactSkinFromLists, GivesAllZeroVerticesTheIdentitySlot) {
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(5), line(2), {{0, 1}, {3}}, {{0, 0}, {1}}, 4, skin), 1);
  EXPECT_EQ(skin.bones()[0], 5);
  EXPECT_EQ(skin.weights[0], 1.0f);
  EXPECT_EQ(skin.bones()[1], 3);
}

TEST(CompactSkinFromLists, RenormalisesOldExportsWeights) {
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), line(1), {{0, 1}}, {{0.2, 0.2}}, 4, skin), 1);
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(weight_of(skin, 0, 1), 0.5f, 1e-6f);
}

TEST(CompactSkinBones, KnowsTheLargestIndexOfWhatWasSetLast) {
  CompactSkin skin;
  EXPECT_EQ(skin.largest_bone(), 0);
  skin.set_bones({3, 0, 65535, 7});
  EXPECT_EQ(skin.largest_bone(), 65535);
  skin.set_bones({1, 2});
  EXPECT_EQ(skin.largest_bone(), 2);
  EXPECT_EQ(skin.bones(), (std::vector<std::uint16_t>{1, 2}));
  skin.set_bones({});
  EXPECT_EQ(skin.largest_bone(), 0);
}

TEST(CompactSkinBones, ABuiltSkinKnowsItsLargestIndex) {
  CompactSkin skin;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(3, 3);
  W(0, 0) = 1.0;
  W(1, 2) = 1.0;  // vertex 2 has no weight: the identity entry, index #bones = 3
  build_compact_skin(bones(3), line(3), W, kMaxInfluences, skin);
  EXPECT_EQ(skin.largest_bone(), 3);
  EXPECT_EQ(skin.largest_bone(), *std::max_element(skin.bones().begin(), skin.bones().end()));
}

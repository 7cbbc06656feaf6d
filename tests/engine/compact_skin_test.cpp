// Building compact fixed-stride influences from dense and per-vertex weights,
// and the bound that decides which weights may be dropped.
#include "kinema/runtime/compact_skin.h"

#include <gtest/gtest.h>

#include <random>

#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/error.h"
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
    if (skin.bone(vertex, k) == bone) w += skin.weight(vertex, k);
  return w;
}

float weight_sum(const CompactSkin& skin, size_t vertex) {
  float w = 0;
  for (int k = 0; k < skin.influences; ++k) w += skin.weight(vertex, k);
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
  EXPECT_EQ(skin.weight(0, 1), 0.0f);
  EXPECT_EQ(skin.bone(0, 1), 0);
  EXPECT_EQ(skin.weight(0, 2), 0.0f);
  EXPECT_EQ(skin.weight(0, 0), 1.0f);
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
  for (size_t j = 0; j < 2; ++j) EXPECT_NEAR(weight_sum(skin, j), 1.0f, 1e-6f) << "vertex " << j;
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.75f, 1e-6f);
}

TEST(CompactSkin, GivesUnweightedVerticesTheIdentitySlot) {
  Eigen::MatrixXd W(2, 2);
  W << 0, 0,  //
      0.3, 0.7;
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), line(2), W, kMaxInfluences, skin), 1);
  EXPECT_EQ(skin.bone(0, 0), 2);  // == #bones: the palette's trailing identity
  EXPECT_EQ(skin.weight(0, 0), 1.0f);
  EXPECT_EQ(skin.weight(0, 1), 0.0f);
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
  EXPECT_EQ(skin.bone(0, 0), 5);
  EXPECT_EQ(skin.weight(0, 0), 1.0f);
  EXPECT_EQ(skin.bone(1, 0), 3);
}

TEST(CompactSkinFromLists, RenormalisesOldExportsWeights) {
  CompactSkin skin;
  EXPECT_EQ(build_compact_skin(bones(2), line(1), {{0, 1}}, {{0.2, 0.2}}, 4, skin), 1);
  EXPECT_NEAR(weight_of(skin, 0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(weight_of(skin, 0, 1), 0.5f, 1e-6f);
}

TEST(PackCompactSkin, KeepsBoneIndicesInOneByteWhileEveryIndexIsBelow256) {
  // 255 bones: an unweighted vertex's identity entry is 255, still one byte.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2, 255);
  W(1, 254) = 1.0;
  CompactSkin skin;
  build_compact_skin(bones(255), line(2), W, kMaxInfluences, skin);
  EXPECT_FALSE(skin.wide_bones());
  EXPECT_EQ(skin.bones8.size(), 2u);
  EXPECT_EQ(skin.bone(0, 0), 255);
  EXPECT_EQ(skin.bone(1, 0), 254);
}

TEST(PackCompactSkin, TakesTwoBytesPerIndexFrom256Bones) {
  // 256 bones: the identity entry is 256, past one byte, so every index takes two.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2, 256);
  W(1, 3) = 1.0;
  CompactSkin skin;
  build_compact_skin(bones(256), line(2), W, kMaxInfluences, skin);
  EXPECT_TRUE(skin.wide_bones());
  EXPECT_TRUE(skin.bones8.empty());
  EXPECT_EQ(skin.bones16.size(), 2u);
  EXPECT_EQ(skin.bone(0, 0), 256);
  EXPECT_EQ(skin.bone(1, 0), 3);
}

TEST(PackCompactSkin, StoresAllButSlotZerosWeight) {
  CompactSkin skin;
  pack_compact_skin(4, {7, 3, 2, 0, 1, 0, 0, 0}, {0.5f, 0.25f, 0.25f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f}, skin);
  EXPECT_EQ(skin.vertex_count(), 2u);
  EXPECT_EQ(skin.weights, (std::vector<float>{0.25f, 0.25f, 0.0f, 0.0f, 0.0f, 0.0f}));
  EXPECT_EQ(skin.weight(0, 0), 0.5f);
  EXPECT_EQ(skin.weight(1, 0), 1.0f);
  EXPECT_EQ(skin.bone(0, 0), 7);
  // One slot per vertex stores no weight at all.
  pack_compact_skin(1, {4, 5}, {1.0f, 1.0f}, skin);
  EXPECT_TRUE(skin.weights.empty());
  EXPECT_EQ(skin.vertex_count(), 2u);
  EXPECT_EQ(skin.weight(1, 0), 1.0f);
}

TEST(PackCompactSkin, DerivesSlotZeroSoThatRowsNotSummingToExactlyOneDo) {
  // Ten float tenths add up to 1.0000001 in float; the second row is 4e-5 over.
  std::vector<std::uint16_t> bone_slots(24);
  std::vector<float> weights(24, 0.0f);
  for (int k = 0; k < 10; ++k) {
    bone_slots[k] = static_cast<std::uint16_t>(k);
    weights[k] = 0.1f;
  }
  weights[12] = 0.50004f, weights[13] = 0.25f, weights[14] = 0.25f;
  CompactSkin skin;
  pack_compact_skin(12, bone_slots, weights, skin);
  for (std::size_t j = 0; j < 2; ++j) {
    float others = 0.0f;
    double row = 0.0;
    for (int k = 1; k < 12; ++k) others += skin.weight(j, k);
    for (int k = 0; k < 12; ++k) row += skin.weight(j, k);
    EXPECT_EQ(skin.weight(j, 0), 1.0f - others) << "vertex " << j;
    EXPECT_NEAR(row, 1.0, 1.2e-7) << "vertex " << j;
  }
  EXPECT_EQ(skin.weight(1, 0), 0.5f);  // the excess 4e-5 is gone
}

TEST(PackCompactSkin, RejectsARowThatDoesNotSumToOne) {
  CompactSkin skin;
  try {
    pack_compact_skin(2, {0, 1, 0, 1}, {0.5f, 0.5f, 0.5f, 0.25f}, skin);
    FAIL() << "accepted a row summing to 0.75";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "vertex 1");
    EXPECT_NE(e.problem().find("sum to 0.75"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pack_compact_skin(2, {0, 1, 0}, {0.5f, 0.5f, 1.0f}, skin), Error);  // not whole vertices
  EXPECT_THROW(pack_compact_skin(2, {0, 1}, {0.5f, 0.5f, 0.0f}, skin), Error);     // sizes differ
}

TEST(PackCompactSkin, KeepsADenseRowsNegativeWeightsAndSkinsItWithinAMillionthOfTheSize) {
  // A course-style bounded-biharmonic row: 18 non-zero weights, small
  // negatives among them, on a chain of 18 bones bent at every joint.
  Skeleton s = bones(18);
  for (int i = 1; i < 18; ++i) {
    s[i].parent = i - 1;
    s[i].rest_T.translation() = Eigen::Vector3d(i, 0, 0);
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(3, 18), V(3, 3);
  // The positive weights (1 + i), scaled so that with the four negatives the row sums to 1.
  for (int i = 0; i < 18; ++i) W(0, i) = W(1, 17 - i) = i % 4 == 3 ? -7.5e-5 : (1.0 + i) * (1.0 + 3e-4) / 131.0;
  W(2, 5) = 1.0;
  V << 4.5, 0.3, 0.0, 12.5, -0.2, 0.1, 5.5, 0.0, 0.2;
  CompactSkin skin;
  ASSERT_EQ(build_compact_skin(s, V, W, kMaxInfluences, skin), 0);
  ASSERT_EQ(skin.influences, 24);
  EXPECT_EQ(skin.negative_weights, 8u);
  // Stored weights are the file's rounded to float; slot 0's, derived from 17
  // float weights, carries their summed rounding too (1.1e-7 here).
  for (std::size_t j = 0; j < 2; ++j)
    for (int k = 0; k < 18; ++k)
      EXPECT_NEAR(skin.weight(j, k), W(j, skin.bone(j, k)), k == 0 ? 2e-7 : 1e-7) << "vertex " << j << " slot " << k;
  std::vector<float> rest, palette, positions(9);
  for (int j = 0; j < 3; ++j)
    for (int c = 0; c < 3; ++c) rest.push_back(static_cast<float>(V(j, c)));
  for (Bone& bone : s) bone.xzx = Eigen::Vector3d(10.0, 25.0, -15.0);
  Transforms T;
  forward_kinematics(s, T);
  Eigen::MatrixXd exact;
  linear_blend_skinning(V, s, T, W, exact);
  const double size = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  bone_palette(T, palette);
  for (SkinSimd simd : {SkinSimd::Scalar, SkinSimd::Avx2, SkinSimd::Avx512}) {
    if (!skin_simd_supported(simd)) continue;
    SkinJob job;
    job.skin = &skin;
    job.rest_positions = rest.data();
    job.palette = palette.data();
    job.palette_bones = palette.size() / 12;
    job.positions = positions.data();
    job.simd = simd;
    job.Run();
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(positions[3 * j + c], exact(j, c), 1e-6 * size) << skin_simd_name(simd) << " vertex " << j;
  }
}

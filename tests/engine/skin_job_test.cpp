// SkinJob: every validation rule, and hand-derived poses for LBS and DQS.
#include "kinema/runtime/skin_job.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/error.h"

namespace kinema {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Affine3d rotation_z(double degrees) {
  return Eigen::Affine3d(Eigen::AngleAxisd(degrees * kPi / 180.0, Eigen::Vector3d::UnitZ()));
}

// One-vertex (or few-vertex) skins and the job that skins them.
struct Rig {
  CompactSkin skin;
  std::vector<float> rest, rest_normals, palette, out, out_normals;

  Rig(const Transforms& T, int influences, const std::vector<std::uint16_t>& bones,
      const std::vector<float>& weights, const std::vector<float>& positions,
      const std::vector<float>& normals) {
    skin.influences = influences;
    skin.set_bones(bones);
    skin.weights = weights;
    rest = positions;
    rest_normals = normals;
    bone_palette(T, palette);
    out.assign(positions.size(), -7.0f);
    out_normals.assign(normals.size(), -7.0f);
  }

  SkinJob job(SkinningMethod method) {
    SkinJob job;
    job.method = method;
    job.skin = &skin;
    job.rest_positions = rest.data();
    job.rest_normals = rest_normals.empty() ? nullptr : rest_normals.data();
    job.palette = palette.data();
    job.palette_bones = palette.size() / 12;
    job.positions = out.data();
    job.normals = rest_normals.empty() ? nullptr : out_normals.data();
    return job;
  }
};

Rig two_bone_rig() {
  return Rig({Eigen::Affine3d::Identity(), rotation_z(90)}, 2, {0, 1}, {0.5f, 0.5f}, {1, 0, 0}, {1, 0, 0});
}

void set_bone(CompactSkin& skin, std::size_t slot, std::uint16_t bone) {
  std::vector<std::uint16_t> bones = skin.bones();
  bones[slot] = bone;
  skin.set_bones(std::move(bones));
}

void expect_rejected(const SkinJob& job, const std::string& words) {
  try {
    job.Validate();
    FAIL() << "accepted, expected a rejection mentioning '" << words << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SkinJobValidate, AcceptsAWellFormedJob) {
  Rig rig = two_bone_rig();
  EXPECT_NO_THROW(rig.job(SkinningMethod::Lbs).Validate());
}

TEST(SkinJobValidate, RejectsNullSkin) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.skin = nullptr;
  expect_rejected(job, "no skin");
}

TEST(SkinJobValidate, RejectsNullRestPositions) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.rest_positions = nullptr;
  expect_rejected(job, "no rest positions");
}

TEST(SkinJobValidate, RejectsNullOutputPositions) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.positions = nullptr;
  expect_rejected(job, "no output positions");
}

TEST(SkinJobValidate, RejectsNullPalette) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.palette = nullptr;
  expect_rejected(job, "no bone palette");
}

TEST(SkinJobValidate, RejectsZeroVertices) {
  Rig rig = two_bone_rig();
  rig.skin.set_bones({});
  rig.skin.weights.clear();
  expect_rejected(rig.job(SkinningMethod::Lbs), "no vertices");
}

TEST(SkinJobValidate, RejectsZeroInfluences) {
  Rig rig = two_bone_rig();
  rig.skin.influences = 0;
  expect_rejected(rig.job(SkinningMethod::Lbs), "influences per vertex is 0, not a stride");
}

TEST(SkinJobValidate, RejectsNineInfluencesWhichNoKernelHas) {
  Rig rig = two_bone_rig();
  rig.skin.influences = 9;
  rig.skin.set_bones(std::vector<std::uint16_t>(9, 0));
  rig.skin.weights.assign(9, 1.0f / 9);
  expect_rejected(rig.job(SkinningMethod::Lbs), "influences per vertex is 9, not a stride");
}

TEST(SkinJobValidate, RejectsBonesAndWeightsOfDifferentSizes) {
  Rig rig = two_bone_rig();
  rig.skin.weights.push_back(0.0f);
  expect_rejected(rig.job(SkinningMethod::Lbs), "bone indices but");
}

TEST(SkinJobValidate, RejectsBoneIndexOutsideThePalette) {
  Rig rig = two_bone_rig();
  set_bone(rig.skin, 1, 3);  // the palette has 2 bones + the identity: 3 entries
  expect_rejected(rig.job(SkinningMethod::Lbs), "bone index 3 is outside the palette's 3 entries");
}

TEST(SkinJobValidate, RejectsAnOutOfRangeBoneAnywhereInALargeSkin) {
  // The skin's largest index is found wherever it sits, also after a later change.
  for (std::size_t slot : {0, 63, 64, 1000, 1998, 1999}) {
    Rig rig({Eigen::Affine3d::Identity()}, 2, std::vector<std::uint16_t>(2000, 1),
            std::vector<float>(2000, 0.5f), std::vector<float>(3000, 0.0f), {});
    EXPECT_NO_THROW(rig.job(SkinningMethod::Lbs).Validate());
    set_bone(rig.skin, slot, 40000);
    expect_rejected(rig.job(SkinningMethod::Lbs), "bone index 40000");
  }
}

TEST(SkinJobValidate, RejectsRestNormalsWithoutOutput) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.normals = nullptr;
  expect_rejected(job, "no output for the normals");
}

TEST(SkinJobValidate, RejectsOutputNormalsWithoutRestNormals) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.rest_normals = nullptr;
  expect_rejected(job, "no rest normals");
}

TEST(SkinJobValidate, RejectsZeroThreads) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.threads = 0;
  expect_rejected(job, "threads is 0");
}

TEST(SkinJobValidate, RejectsAForcedPathTheCpuLacks) {
  SkinSimd missing = SkinSimd::Automatic;
  for (SkinSimd simd : {SkinSimd::Avx512, SkinSimd::Avx2})
    if (!skin_simd_supported(simd)) missing = simd;
  if (missing == SkinSimd::Automatic) GTEST_SKIP() << "this CPU runs every path";
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.simd = missing;
  expect_rejected(job, "this CPU cannot run");
}

TEST(SkinJobRun, WritesNothingWhenInvalid) {
  Rig rig = two_bone_rig();
  SkinJob job = rig.job(SkinningMethod::Lbs);
  job.threads = 0;
  EXPECT_THROW(job.Run(), Error);
  EXPECT_EQ(rig.out, std::vector<float>(3, -7.0f));
  EXPECT_EQ(rig.out_normals, std::vector<float>(3, -7.0f));
}

// A bad index in any thread's range stops the whole run before anything is written.
TEST(SkinJobRun, AnOutOfRangeBoneInAnyThreadsRangeWritesNothing) {
  constexpr std::size_t kVertices = 4 * 32768 + 5;  // enough for four threads
  for (int threads : {2, 4})
    for (std::size_t vertex : {std::size_t{0}, kVertices / 2 + 3, kVertices - 1}) {
      Rig rig({Eigen::Affine3d::Identity()}, 1, std::vector<std::uint16_t>(kVertices, 0),
              std::vector<float>(kVertices, 1.0f), std::vector<float>(3 * kVertices, 1.0f), {});
      set_bone(rig.skin, vertex, 2);  // the palette has 1 bone + the identity
      SkinJob job = rig.job(SkinningMethod::Lbs);
      job.threads = threads;
      try {
        job.Run();
        ADD_FAILURE() << "ran with bone index 2 at vertex " << vertex;
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bone index 2 is outside the palette's 2 entries"), std::string::npos)
            << e.what();
      }
      EXPECT_EQ(rig.out, std::vector<float>(3 * kVertices, -7.0f)) << threads << " threads, vertex " << vertex;
      set_bone(rig.skin, vertex, 1);
      job.Run();
      EXPECT_EQ(rig.out, std::vector<float>(3 * kVertices, 1.0f)) << threads << " threads, vertex " << vertex;
    }
}

TEST(SkinningMethodName, RoundTripsThroughParse) {
  for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
    SkinningMethod parsed = method == SkinningMethod::Lbs ? SkinningMethod::Dqs : SkinningMethod::Lbs;
    EXPECT_TRUE(parse_skinning_method(skinning_method_name(method), parsed));
    EXPECT_EQ(parsed, method);
  }
  SkinningMethod unchanged = SkinningMethod::Lbs;
  EXPECT_FALSE(parse_skinning_method("slerp", unchanged));
}

// Every hand-derived case runs on every path this CPU has.
class SkinJobPaths : public ::testing::TestWithParam<SkinSimd> {
 protected:
  void SetUp() override {
    if (!skin_simd_supported(GetParam())) GTEST_SKIP() << skin_simd_name(GetParam()) << " missing";
  }
  void run(Rig& rig, SkinningMethod method) {
    SkinJob job = rig.job(method);
    job.simd = GetParam();
    job.Run();
  }
};

void expect_near3(const std::vector<float>& v, std::size_t j, double x, double y, double z) {
  EXPECT_NEAR(v[3 * j], x, 1e-6);
  EXPECT_NEAR(v[3 * j + 1], y, 1e-6);
  EXPECT_NEAR(v[3 * j + 2], z, 1e-6);
}

// The SIMD paths work on blocks of 8 vertices: repeat one vertex 19 times so
// two blocks and a scalar tail all see it.
Rig repeated(const Transforms& T, std::vector<std::uint16_t> bones, std::vector<float> weights,
             std::vector<float> position, std::vector<float> normal) {
  const int influences = static_cast<int>(bones.size());
  std::vector<std::uint16_t> all_bones;
  std::vector<float> all_weights, positions, normals;
  for (int j = 0; j < 19; ++j) {
    all_bones.insert(all_bones.end(), bones.begin(), bones.end());
    all_weights.insert(all_weights.end(), weights.begin(), weights.end());
    positions.insert(positions.end(), position.begin(), position.end());
    normals.insert(normals.end(), normal.begin(), normal.end());
  }
  return Rig(T, influences, all_bones, all_weights, positions, normals);
}

TEST_P(SkinJobPaths, LbsPutsAnEvenlyWeightedVertexHalfwayBetweenItsBones) {
  // Bone 1 turns (1,0,0) into (0,1,0); the average is (½,½,0). The blended
  // matrix ½(I + Rz90) has inverse transpose [[1,−1],[1,1]] in xy, taking the
  // normal (1,0,0) to (1,1,0)/√2.
  Rig rig = repeated({Eigen::Affine3d::Identity(), rotation_z(90)}, {0, 1}, {0.5f, 0.5f}, {1, 0, 0}, {1, 0, 0});
  run(rig, SkinningMethod::Lbs);
  for (std::size_t j = 0; j < 19; ++j) {
    expect_near3(rig.out, j, 0.5, 0.5, 0.0);
    expect_near3(rig.out_normals, j, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  }
}

TEST_P(SkinJobPaths, DqsTurnsAnEvenlyWeightedVertexHalfwayAlongTheArc) {
  // Blending the identity and a 90° turn gives the 45° turn: the vertex keeps its radius.
  Rig rig = repeated({Eigen::Affine3d::Identity(), rotation_z(90)}, {0, 1}, {0.5f, 0.5f}, {1, 0, 0}, {1, 0, 0});
  run(rig, SkinningMethod::Dqs);
  for (std::size_t j = 0; j < 19; ++j) {
    expect_near3(rig.out, j, std::sqrt(0.5), std::sqrt(0.5), 0.0);
    expect_near3(rig.out_normals, j, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  }
}

TEST_P(SkinJobPaths, PureTranslationMovesPositionsAndKeepsNormals) {
  const Eigen::Affine3d shift(Eigen::Translation3d(1, 2, 3));
  for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
    Rig rig = repeated({shift}, {0}, {1.0f}, {0.5f, -1.0f, 2.0f}, {0, 0.6f, 0.8f});
    run(rig, method);
    for (std::size_t j = 0; j < 19; ++j) {
      expect_near3(rig.out, j, 1.5, 1.0, 5.0);
      expect_near3(rig.out_normals, j, 0.0, 0.6, 0.8);
    }
  }
}

TEST_P(SkinJobPaths, QuarterTurnAboutZMapsXToY) {
  Eigen::Affine3d T = rotation_z(90);
  T.translation() = Eigen::Vector3d(0, 0, 1);
  for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
    Rig rig = repeated({T}, {0}, {1.0f}, {2, 0, 0}, {1, 0, 0});
    run(rig, method);
    for (std::size_t j = 0; j < 19; ++j) {
      expect_near3(rig.out, j, 0.0, 2.0, 1.0);
      expect_near3(rig.out_normals, j, 0.0, 1.0, 0.0);
    }
  }
}

TEST_P(SkinJobPaths, DqsBlendsAntipodalQuaternionsOnTheShortArc) {
  // Turns of +170° and −170° are 20° apart through 180°; their quaternions
  // have a negative dot product. Blended on the short arc the result is the
  // 180° turn, (1,0,0) -> (−1,0,0); without the sign flip it would be the identity.
  Rig rig = repeated({rotation_z(170), rotation_z(-170)}, {0, 1}, {0.5f, 0.5f}, {1, 0, 0}, {0, 1, 0});
  run(rig, SkinningMethod::Dqs);
  for (std::size_t j = 0; j < 19; ++j) {
    expect_near3(rig.out, j, -1.0, 0.0, 0.0);
    expect_near3(rig.out_normals, j, 0.0, -1.0, 0.0);
  }
}

TEST_P(SkinJobPaths, LbsKeepsNormalsOnTheirSideUnderAMirror) {
  // A mirror in x: M⁻ᵀ = M, so the normal (1,0,0) becomes (−1,0,0); the
  // cofactor matrix alone (det = −1) would point it the other way.
  Eigen::Affine3d mirror = Eigen::Affine3d::Identity();
  mirror.linear().diagonal() << -1, 1, 1;
  Rig rig = repeated({mirror}, {0}, {1.0f}, {1, 2, 3}, {1, 0, 0});
  run(rig, SkinningMethod::Lbs);
  for (std::size_t j = 0; j < 19; ++j) {
    expect_near3(rig.out, j, -1.0, 2.0, 3.0);
    expect_near3(rig.out_normals, j, -1.0, 0.0, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryPath, SkinJobPaths,
                         ::testing::Values(SkinSimd::Scalar, SkinSimd::Avx2, SkinSimd::Avx512),
                         [](const auto& info) { return std::string(skin_simd_name(info.param)); });

}  // namespace
}  // namespace kinema

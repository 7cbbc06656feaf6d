// SkinJob against skin_reference on random rigs, on every path this CPU has,
// and DQS against LBS on a twisted cylinder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/skin_job.h"

namespace kinema {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Random rig: rigid bones, #influences slots per vertex with random positive
// weights summing to 1 (a few slots left at weight 0, as compaction leaves
// them), positions in a box of size 10 around (3, -2, 5), unit normals.
struct RandomRig {
  Transforms T;
  CompactSkin skin;
  Eigen::MatrixXd V, N;
  std::vector<float> rest, rest_normals, palette;

  RandomRig(int bones, int influences, std::size_t vertices, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < bones; ++i) {
      Eigen::Affine3d M(Eigen::Quaterniond(Eigen::Vector4d::Random()).normalized());
      M.translation() = Eigen::Vector3d(unit(random), unit(random), unit(random)) * 4.0;
      T.push_back(M);
    }
    std::uniform_int_distribution<int> bone(0, bones);  // #bones is the identity entry
    skin.influences = influences;
    V.resize(vertices, 3);
    N.resize(vertices, 3);
    std::vector<std::uint16_t> indices;
    for (std::size_t j = 0; j < vertices; ++j) {
      double sum = 0.0;
      std::vector<double> w(influences);
      for (int k = 0; k < influences; ++k) {
        w[k] = (k > 0 && random() % 5 == 0) ? 0.0 : 0.05 + std::abs(unit(random));
        sum += w[k];
      }
      for (int k = 0; k < influences; ++k) {
        indices.push_back(static_cast<std::uint16_t>(w[k] > 0.0 ? bone(random) : 0));
        skin.weights.push_back(static_cast<float>(w[k] / sum));
      }
      V.row(j) = Eigen::RowVector3d(3 + 5 * unit(random), -2 + 5 * unit(random), 5 + 5 * unit(random));
      N.row(j) = Eigen::RowVector3d(unit(random), unit(random), unit(random)).normalized();
    }
    skin.set_bones(std::move(indices));
    for (std::size_t j = 0; j < vertices; ++j)
      for (int c = 0; c < 3; ++c) {
        rest.push_back(static_cast<float>(V(j, c)));
        rest_normals.push_back(static_cast<float>(N(j, c)));
      }
    bone_palette(T, palette);
  }

  double diagonal() const { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }
};

using Case = std::tuple<SkinningMethod, SkinSimd, int /*threads*/, int /*influences*/>;

class SkinJobMatchesReference : public ::testing::TestWithParam<Case> {};

TEST_P(SkinJobMatchesReference, WithinToleranceOfTheModelSize) {
  const auto [method, simd, threads, influences] = GetParam();
  if (!skin_simd_supported(simd)) GTEST_SKIP() << skin_simd_name(simd) << " missing";
  // With two threads, enough vertices for both to get work; never a multiple of 8.
  const std::size_t vertices = threads > 1 ? 2 * 32768 + 13 : 4109;
  RandomRig rig(37, influences, vertices, 1000u + influences);
  std::vector<float> positions(3 * vertices), normals(3 * vertices);
  SkinJob job;
  job.method = method;
  job.skin = &rig.skin;
  job.rest_positions = rig.rest.data();
  job.rest_normals = rig.rest_normals.data();
  job.palette = rig.palette.data();
  job.palette_bones = rig.palette.size() / 12;
  job.threads = threads;
  job.simd = simd;
  job.positions = positions.data();
  job.normals = normals.data();
  job.Run();

  Eigen::MatrixXd U, NU;
  skin_reference(method, rig.skin, rig.V, rig.N, rig.T, U, NU);
  double position_error = 0.0, normal_error = 0.0;
  for (std::size_t j = 0; j < vertices; ++j)
    for (int c = 0; c < 3; ++c) {
      position_error = std::max(position_error, std::abs(positions[3 * j + c] - U(j, c)));
      normal_error = std::max(normal_error, std::abs(normals[3 * j + c] - NU(j, c)));
    }
  EXPECT_LE(position_error, 1e-5 * rig.diagonal());
  EXPECT_LE(normal_error, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(
    EveryPath, SkinJobMatchesReference,
    ::testing::Combine(::testing::Values(SkinningMethod::Lbs, SkinningMethod::Dqs),
                       ::testing::Values(SkinSimd::Scalar, SkinSimd::Avx2, SkinSimd::Avx512),
                       ::testing::Values(1, 2), ::testing::Values(1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 24, 32)),
    [](const auto& info) {
      return std::string(skinning_method_name(std::get<0>(info.param))) + "_" +
             skin_simd_name(std::get<1>(info.param)) + "_threads" +
             std::to_string(std::get<2>(info.param)) + "_influences" +
             std::to_string(std::get<3>(info.param));
    });

TEST(SkinJob, PositionsOnlyMatchesTheReference) {
  RandomRig rig(5, 4, 1001, 7u);
  for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
    std::vector<float> positions(3 * 1001);
    SkinJob job;
    job.method = method;
    job.skin = &rig.skin;
    job.rest_positions = rig.rest.data();
    job.palette = rig.palette.data();
    job.palette_bones = rig.palette.size() / 12;
    job.positions = positions.data();
    job.Run();
    Eigen::MatrixXd U, NU;
    skin_reference(method, rig.skin, rig.V, Eigen::MatrixXd(0, 3), rig.T, U, NU);
    EXPECT_EQ(NU.rows(), 0);
    for (std::size_t j = 0; j < 1001; ++j)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(positions[3 * j + c], U(j, c), 1e-5 * rig.diagonal());
  }
}

TEST(SkinReference, LbsNormalsFollowTheInverseTransposeOfTheBlend) {
  // Independent route: blend the 4×4 matrices, invert, transpose, normalise.
  RandomRig rig(9, 3, 200, 11u);
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, rig.skin, rig.V, rig.N, rig.T, U, NU);
  for (Eigen::Index j = 0; j < 200; ++j) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    for (int k = 0; k < 3; ++k) {
      const std::size_t bone = rig.skin.bones()[j * 3 + k];
      M += rig.skin.weights[j * 3 + k] *
           (bone < rig.T.size() ? rig.T[bone].matrix() : Eigen::Matrix4d::Identity());
    }
    const Eigen::Vector3d n = (M.topLeftCorner<3, 3>().inverse().transpose() * rig.N.row(j).transpose()).normalized();
    EXPECT_LT((NU.row(j).transpose() - n).norm(), 1e-9);
  }
}

TEST(SkinJob, SingularLbsBlendGivesAZeroNormalNotNan) {
  // ½(I + Rx(180°)) = diag(1, 0, 0): no inverse; the cofactor matrix is 0.
  CompactSkin skin;
  skin.influences = 2;
  skin.set_bones({0, 1});
  skin.weights.assign({0.5f, 0.5f});
  Eigen::Affine3d half_turn = Eigen::Affine3d::Identity();
  half_turn.linear().diagonal() << 1, -1, -1;  // exactly, unlike AngleAxisd(π)
  const Transforms T = {Eigen::Affine3d::Identity(), half_turn};
  std::vector<float> palette, rest = {0, 1, 0}, rest_normal = {0, 1, 0}, position(3), normal(3, 7.0f);
  bone_palette(T, palette);
  SkinJob job;
  job.skin = &skin;
  job.rest_positions = rest.data();
  job.rest_normals = rest_normal.data();
  job.palette = palette.data();
  job.palette_bones = 3;
  job.positions = position.data();
  job.normals = normal.data();
  job.Run();
  Eigen::MatrixXd U, NU;
  skin_reference(SkinningMethod::Lbs, skin, Eigen::RowVector3d(0, 1, 0), Eigen::RowVector3d(0, 1, 0), T, U, NU);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(normal[c], 0.0f);
    EXPECT_EQ(NU(0, c), 0.0);
  }
}

TEST(SkinJob, VerticesWithoutWeightsStayAtRest) {
  // build_compact_skin gives a weightless vertex one slot on the palette's
  // identity entry; under any pose it must not move.
  RandomRig rig(6, 1, 20, 3u);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(20, 6);
  Skeleton skeleton(6);
  for (int i = 0; i < 6; ++i) skeleton[i].weight_index = i;
  for (int j = 0; j < 20; j += 2) W(j, j % 6) = 1.0;  // odd vertices have no weight
  CompactSkin skin;
  build_compact_skin(skeleton, rig.V, W, 4, skin);
  for (SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
    std::vector<float> positions(60), normals(60);
    SkinJob job;
    job.method = method;
    job.skin = &skin;
    job.rest_positions = rig.rest.data();
    job.rest_normals = rig.rest_normals.data();
    job.palette = rig.palette.data();
    job.palette_bones = rig.palette.size() / 12;
    job.positions = positions.data();
    job.normals = normals.data();
    job.Run();
    for (std::size_t j = 1; j < 20; j += 2)
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(positions[3 * j + c], rig.rest[3 * j + c], 1e-6);
        EXPECT_NEAR(normals[3 * j + c], rig.rest_normals[3 * j + c], 1e-6);
      }
  }
}

// A cylinder of radius 1 along x, from −2 to 2, on two bones meeting at x = 0:
// bone 0 holds x < 0, bone 1 (twisted about x by `twist` degrees) holds x > 0,
// with weights blending linearly over [−1, 1]. Returns the smallest distance
// from the x axis among the posed vertices of the ring at x = 0.
double joint_radius(SkinningMethod method, double twist) {
  std::vector<float> rest;
  std::vector<std::uint16_t> bones;
  std::vector<float> weights;
  for (int ring = 0; ring <= 8; ++ring) {
    const float x = -2.0f + 0.5f * ring;
    const float w1 = std::min(1.0f, std::max(0.0f, 0.5f * (x + 1.0f)));
    for (int step = 0; step < 32; ++step) {
      const double angle = 2.0 * kPi * step / 32;
      rest.insert(rest.end(), {x, static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle))});
      bones.insert(bones.end(), {0, 1});
      weights.insert(weights.end(), {1.0f - w1, w1});
    }
  }
  CompactSkin skin;
  skin.influences = 2;
  skin.set_bones(bones);
  skin.weights = weights;
  std::vector<float> palette, positions(rest.size());
  bone_palette({Eigen::Affine3d::Identity(),
                Eigen::Affine3d(Eigen::AngleAxisd(twist * kPi / 180.0, Eigen::Vector3d::UnitX()))},
               palette);
  SkinJob job;
  job.method = method;
  job.skin = &skin;
  job.rest_positions = rest.data();
  job.palette = palette.data();
  job.palette_bones = 3;
  job.positions = positions.data();
  job.Run();
  double radius = 1e9;
  for (std::size_t j = 4 * 32; j < 5 * 32; ++j)  // ring 4 is x = 0, weights ½, ½
    radius = std::min<double>(radius, std::hypot(positions[3 * j + 1], positions[3 * j + 2]));
  return radius;
}

TEST(SkinJobTwist, LbsCollapsesTheJointOfAHalfTurn) {
  // ½(I + Rx(180°)) projects onto the x axis: the joint ring shrinks to a point.
  EXPECT_LT(joint_radius(SkinningMethod::Lbs, 180.0), 0.01);
}

TEST(SkinJobTwist, DqsKeepsTheJointRadiusOfAHalfTurn) {
  EXPECT_NEAR(joint_radius(SkinningMethod::Dqs, 179.0), 1.0, 0.02);
  EXPECT_NEAR(joint_radius(SkinningMethod::Dqs, 180.0), 1.0, 0.02);
}

TEST(SkinJobTwist, LbsShrinksTheJointOfAQuarterTurnByCos45) {
  // ½(I + Rx(90°)) scales the cross-section by |cos 45°|.
  EXPECT_NEAR(joint_radius(SkinningMethod::Lbs, 90.0), std::sqrt(0.5), 1e-5);
}

}  // namespace
}  // namespace kinema

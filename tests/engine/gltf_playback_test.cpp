// glTF animation playback: the sample rigs against an independent evaluation
// of their JSON (gltf_test_file.h: own base64, own slerp), and hand-made
// channels whose values are worked out by hand below.
#include <gtest/gtest.h>

#include <cmath>

#include "gltf_test_file.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

// Compares every bone's transform with the reference's joint matrix.
void expect_matches_reference(const std::string& path, int clip, const std::vector<double>& times) {
  const kinema::Model model = kinema::load_gltf(path);
  const ReferenceGltf reference(path);
  kinema::Transforms T;
  for (const double t : times) {
    kinema::sample_transform_animation(*model.clips[clip].transforms, t, T);
    ASSERT_EQ(T.size(), model.skeleton.size());
    for (std::size_t b = 0; b < T.size(); ++b) {
      const Eigen::Matrix4d expected = reference.joint_matrix(0, static_cast<int>(b), clip, t);
      EXPECT_LT((T[b].matrix() - expected).cwiseAbs().maxCoeff(), 1e-9 * (1 + expected.cwiseAbs().maxCoeff()))
          << path << " clip " << clip << " t " << t << " bone " << b;
    }
  }
}

kinema::Model load_written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_playback_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return kinema::load_gltf(path);
}

// Bone 0's pose transform at t (its bind pose is the identity in these rigs).
Eigen::Affine3d bone0_at(const kinema::Model& model, double t) {
  kinema::Transforms T;
  kinema::sample_transform_animation(*model.clips.at(0).transforms, t, T);
  return T[0];
}

Eigen::Matrix3d rz(double degrees) { return Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

TEST(GltfPlayback, SimpleSkinMatchesAnIndependentEvaluation) {
  REQUIRE_SHARED_ASSET(path, "gltf/SimpleSkin/SimpleSkin.gltf");
  // Before the start, at keys (0.5 s apart), between keys, at and after the end (5.5 s).
  expect_matches_reference(path, 0, {-1.0, 0.0, 0.5, 0.75, 1.3, 2.0, 3.21, 5.5, 9.0});
}

TEST(GltfPlayback, RiggedSimpleMatchesAnIndependentEvaluationUnderItsMatrixRoot) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedSimple/RiggedSimple.gltf");
  expect_matches_reference(path, 0, {0.0, 0.0417, 0.5, 1.0, 1.77, 2.0833, 3.0});
}

TEST(GltfPlayback, RiggedFigureMatchesAnIndependentEvaluation) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  expect_matches_reference(path, 0, {-0.5, 0.0, 0.3, 0.625, 1.1, 1.25, 2.0});
}

TEST(GltfPlayback, FoxClipsMatchAnIndependentEvaluation) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  expect_matches_reference(path, 0, {0.0, 1.0, 2.345, 3.5});
  expect_matches_reference(path, 1, {0.0, 0.2, 0.7083333, 1.0});
  expect_matches_reference(path, 2, {-0.1, 0.05, 0.6, 1.2});
}

TEST(GltfPlayback, PoseAtPlaysTheClipsTransforms) {
  REQUIRE_SHARED_ASSET(path, "gltf/SimpleSkin/SimpleSkin.gltf");
  const kinema::Model model = kinema::load_gltf(path);
  const ReferenceGltf reference(path);
  kinema::Skeleton posed;
  kinema::Transforms T;
  kinema::pose_at(model, 0, 1.3, posed, T);
  EXPECT_LT((T[1].matrix() - reference.joint_matrix(0, 1, 0, 1.3)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GltfPlayback, StepHoldsEachKeyUntilTheNext) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "STEP", {1, 2, 3}, {1, 0, 0, 2, 0, 0, 3, 0, 0});
  const kinema::Model model = load_written(f, "step");
  EXPECT_EQ(bone0_at(model, 0.0).translation(), Eigen::Vector3d(1, 0, 0));  // before the start
  EXPECT_EQ(bone0_at(model, 1.999).translation(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(bone0_at(model, 2.0).translation(), Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(bone0_at(model, 2.5).translation(), Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(bone0_at(model, 7.0).translation(), Eigen::Vector3d(3, 0, 0));  // after the end
}

TEST(GltfPlayback, LinearTranslationInterpolatesBetweenKeys) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "LINEAR", {0, 2}, {0, 0, 0, 4, -2, 8});
  const kinema::Model model = load_written(f, "linear_translation");
  EXPECT_LT((bone0_at(model, 0.5).translation() - Eigen::Vector3d(1, -0.5, 2)).norm(), 1e-12);
}

TEST(GltfPlayback, LinearRotationTakesTheShorterArc) {
  GltfFile f = two_joint_rig();
  // 90° about z stored as its negation (-q is the same rotation): halfway is 45°, not -135°.
  const float s = static_cast<float>(std::sqrt(0.5));
  add_channel(f, 0, "rotation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0, -s, -s});
  const kinema::Model model = load_written(f, "linear_rotation");
  EXPECT_LT((bone0_at(model, 0.5).linear() - rz(45)).norm(), 1e-6);
  EXPECT_LT((bone0_at(model, 0.25).linear() - rz(22.5)).norm(), 1e-6);
}

TEST(GltfPlayback, CubicSplineTranslationUsesTangentsScaledByTheInterval) {
  GltfFile f = two_joint_rig();
  // Keys at 0 and 2 (h = 2): v0 = 0, out-tangent b0 = (1,0,0); v1 = (4,0,0),
  // in-tangent a1 = (3,0,0). At s = 1/2: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8,
  // p = 1/2·0 + 1/8·2·1 + 1/2·4 − 1/8·2·3 = 1.5.
  add_channel(f, 0, "translation", "CUBICSPLINE", {0, 2}, {9, 9, 9, 0, 0, 0, 1, 0, 0, 3, 0, 0, 4, 0, 0, 9, 9, 9});
  const kinema::Model model = load_written(f, "cubic_translation");
  EXPECT_NEAR(bone0_at(model, 1.0).translation().x(), 1.5, 1e-12);
  EXPECT_EQ(bone0_at(model, -1.0).translation(), Eigen::Vector3d(0, 0, 0));  // the value, not the tangent
  EXPECT_EQ(bone0_at(model, 5.0).translation(), Eigen::Vector3d(4, 0, 0));
}

TEST(GltfPlayback, CubicSplineRotationIsNormalised) {
  GltfFile f = two_joint_rig();
  // Identity to 90° about z with zero tangents: at s = 1/2 the raw mix is
  // (0, 0, s/2, (1+c)/2) with s = c = √½, of angle 2·atan(s/(1+c)) = 45°.
  const float s = static_cast<float>(std::sqrt(0.5));
  add_channel(f, 0, "rotation", "CUBICSPLINE", {0, 1}, {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, s, s, 0, 0, 0, 0});
  const kinema::Model model = load_written(f, "cubic_rotation");
  EXPECT_LT((bone0_at(model, 0.5).linear() - rz(45)).norm(), 1e-6);
}

TEST(GltfPlayback, ChildJointsFollowTheirAnimatedParent) {
  GltfFile f = two_joint_rig();
  const float s = static_cast<float>(std::sqrt(0.5));
  add_channel(f, 0, "rotation", "LINEAR", {0}, {0, 0, s, s});
  const kinema::Model model = load_written(f, "child");
  kinema::Transforms T;
  kinema::sample_transform_animation(*model.clips[0].transforms, 0.0, T);
  // Joint 1 sits at (1,0,0) unrotated relative to joint 0: G1·IBM1 = Rz(90)·Tx(1)·Tx(-1) = Rz(90).
  EXPECT_LT((T[1].matrix() - T[0].matrix()).norm(), 1e-12);
  EXPECT_LT((T[1].linear() - rz(90)).norm(), 1e-6);
  EXPECT_LT(T[1].translation().norm(), 1e-12);
}

TEST(GltfPlayback, ScaleChannelScalesAboutTheJoint) {
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "scale", "LINEAR", {0, 1}, {1, 1, 1, 3, 1, 1});
  const kinema::Model model = load_written(f, "scale");
  EXPECT_LT((bone0_at(model, 0.5).linear() - Eigen::Vector3d(2, 1, 1).asDiagonal().toDenseMatrix()).norm(), 1e-12);
}

TEST(GltfPlayback, AWeightsChannelOnAMeshWithoutMorphTargetsIsRefused) {
  // glTF animates weights only of a mesh that has targets (gltf_morph_test.cpp plays those).
  GltfFile f = two_joint_rig();
  add_channel(f, 0, "translation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0});
  f.doc["animations"][0]["samplers"].push_back({{"input", f.floats({0, 1}, "SCALAR", 1)}, {"output", f.floats({0, 1}, "SCALAR", 1)}});
  f.doc["animations"][0]["channels"].push_back({{"sampler", 1}, {"target", {{"node", 2}, {"path", "weights"}}}});
  try {
    load_written(f, "weights");
    FAIL() << "expected an error";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.place(), "animations[0].channels[1]");
    EXPECT_NE(std::string(e.what()).find("whose mesh has no morph targets"), std::string::npos) << e.what();
  }
}

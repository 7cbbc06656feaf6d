// The project's own default scene, assets/default/figure.json, as committed.
// (That the files are exactly what tools/make_default_scene makes is the ctest
// default_scene_regenerates, registered in tools/CMakeLists.txt.)
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/transformed_tips.h"
#include "test_assets.h"

namespace {

const kinema::Model& figure() {
  static const kinema::Model model = kinema::load_course_rig(kinema_test::source_path("assets/default/figure.json"));
  return model;
}

int bone_named(const std::string& name) {
  for (std::size_t i = 0; i < figure().skeleton.size(); ++i)
    if (figure().skeleton[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

// Connected components of the mesh, as a component index per face.
std::vector<int> face_components(const Eigen::MatrixXi& F, int vertex_count) {
  std::vector<int> root(vertex_count);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) root[find(F(f, k))] = find(F(f, 0));
  std::vector<int> component(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) component[f] = find(F(f, 0));
  return component;
}

TEST(DefaultScene, HasABranchingSkeletonOfSixteenBones) {
  const kinema::Model& model = figure();
  ASSERT_EQ(model.skeleton.size(), 16u);
  EXPECT_EQ(model.skeleton[bone_named("pelvis")].parent, -1);
  EXPECT_EQ(model.skeleton[bone_named("clavicle_l")].parent, bone_named("spine"));
  EXPECT_EQ(model.skeleton[bone_named("clavicle_r")].parent, bone_named("spine"));
  EXPECT_EQ(model.skeleton[bone_named("neck")].parent, bone_named("spine"));
  EXPECT_EQ(model.skeleton[bone_named("thigh_l")].parent, bone_named("pelvis"));
  EXPECT_EQ(model.W.cols(), 16);
}

TEST(DefaultScene, HasAMeshOfClosedCapsulesOnePerBone) {
  const kinema::Model& model = figure();
  EXPECT_GE(model.V.rows(), 2000);
  EXPECT_LE(model.V.rows(), 20000);
  // Each capsule is a closed sphere-like surface: V - E + F = 2 with E = 3F/2.
  EXPECT_EQ(model.F.rows(), 2 * model.V.rows() - 4 * 16);
  const std::vector<int> component = face_components(model.F, static_cast<int>(model.V.rows()));
  EXPECT_EQ(std::set<int>(component.begin(), component.end()).size(), 16u);
}

TEST(DefaultScene, EveryEdgeIsSharedByTwoConsistentlyOrientedFaces) {
  const Eigen::MatrixXi& F = figure().F;
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{F(f, k), F(f, (k + 1) % 3)}];
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " used twice in one direction";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge " << edge.first << "-" << edge.second
                                                             << " has no opposite (a hole)";
  }
}

TEST(DefaultScene, EveryCapsuleFacesOutward) {
  // The signed volume of a closed surface is positive when its triangles are
  // counter-clockwise seen from outside.
  const kinema::Model& model = figure();
  const std::vector<int> component = face_components(model.F, static_cast<int>(model.V.rows()));
  std::map<int, double> volume;
  for (Eigen::Index f = 0; f < model.F.rows(); ++f) {
    const Eigen::Vector3d a = model.V.row(model.F(f, 0)), b = model.V.row(model.F(f, 1)),
                          c = model.V.row(model.F(f, 2));
    volume[component[f]] += a.dot(b.cross(c)) / 6.0;
  }
  for (const auto& [root, v] : volume) EXPECT_GT(v, 1e-5) << "capsule of vertex " << root;
}

TEST(DefaultScene, WeightsAreNonNegativeAndSumToOne) {
  const Eigen::MatrixXd& W = figure().W;
  EXPECT_GE(W.minCoeff(), 0.0);
  EXPECT_LT((W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  EXPECT_EQ(figure().renormalised_vertices, 0);
}

TEST(DefaultScene, JointsBlendBetweenTheirTwoBones) {
  // Some vertex near the elbow is shared half and half by upper arm and forearm.
  const kinema::Model& model = figure();
  const int upper = bone_named("upper_arm_l"), fore = bone_named("forearm_l");
  bool shared = false;
  for (Eigen::Index j = 0; j < model.W.rows(); ++j)
    shared |= std::abs(model.W(j, upper) - 0.5) < 0.1 && std::abs(model.W(j, fore) - 0.5) < 0.1;
  EXPECT_TRUE(shared);
}

TEST(DefaultScene, RestPoseIsWithinEveryLimit) {
  for (const kinema::Bone& bone : figure().skeleton) {
    EXPECT_TRUE((bone.xzx_min.array() <= 0).all() && (bone.xzx_max.array() >= 0).all()) << bone.name;
    EXPECT_TRUE(std::isfinite(bone.xzx_min.sum()) && std::isfinite(bone.xzx_max.sum())) << bone.name;
  }
}

TEST(DefaultScene, EveryAnimationKeyIsWithinTheLimits) {
  ASSERT_EQ(figure().clips.size(), 1u);
  for (const kinema::Track& track : figure().clips[0].tracks) {
    const kinema::Bone& bone = figure().skeleton[track.bone];
    for (const kinema::Keyframe& key : track.keys)
      EXPECT_TRUE((key.second.array() >= bone.xzx_min.array()).all() &&
                  (key.second.array() <= bone.xzx_max.array()).all())
          << bone.name << " at t = " << key.first;
  }
}

TEST(DefaultScene, InterpolatedAnimationStaysWithinTheLimits) {
  const kinema::Clip& clip = figure().clips.at(0);
  for (double t = clip.start(); t <= clip.end(); t += 0.01)
    for (const kinema::Track& track : clip.tracks) {
      const kinema::Bone& bone = figure().skeleton[track.bone];
      const Eigen::Vector3d xzx = kinema::sample_track(track, t);
      ASSERT_TRUE((xzx.array() >= bone.xzx_min.array()).all() && (xzx.array() <= bone.xzx_max.array()).all())
          << bone.name << " at t = " << t << ": " << xzx.transpose();
    }
}

TEST(DefaultScene, AnimationLoopsOverFourSeconds) {
  const kinema::Clip& clip = figure().clips.at(0);
  EXPECT_EQ(clip.start(), 0.0);
  EXPECT_EQ(clip.end(), 4.0);
  for (const kinema::Track& track : clip.tracks) {
    EXPECT_EQ(track.keys.front().first, 0.0);
    EXPECT_EQ(track.keys.back().first, 4.0);
    EXPECT_EQ(track.keys.front().second, track.keys.back().second) << figure().skeleton[track.bone].name;
  }
}

TEST(DefaultScene, WavesTheRightHandAboveTheShoulderAndLowersTheLeft) {
  kinema::Skeleton posed;
  kinema::Transforms T;
  kinema::pose_at(figure(), 0, 2.0, posed, T);
  const Eigen::VectorXi bones = (Eigen::VectorXi(4) << bone_named("hand_r"), bone_named("clavicle_r"),
                                 bone_named("hand_l"), bone_named("clavicle_l"))
                                    .finished();
  const Eigen::VectorXd tips = kinema::transformed_tips(posed, T, bones);
  EXPECT_GT(tips[1], tips[4] + 0.2);   // right hand well above the right shoulder
  EXPECT_LT(tips[7], tips[10] - 0.2);  // left hand well below the left shoulder
}

TEST(DefaultScene, NodsTheHeadForward) {
  kinema::Skeleton posed;
  kinema::Transforms T;
  kinema::pose_at(figure(), 0, 1.0, posed, T);  // neck bent +15 degrees
  const Eigen::VectorXd tip = kinema::transformed_tips(posed, T, Eigen::VectorXi::Constant(1, bone_named("head")));
  EXPECT_GT(tip[2], 0.05);  // the figure faces +z
}

TEST(DefaultScene, ConstrainsTheHandsForIk) {
  EXPECT_EQ(figure().ik_effectors, (std::vector<int>{bone_named("hand_l"), bone_named("hand_r")}));
}

}  // namespace

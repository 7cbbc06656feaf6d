// Clip time ranges, and posing a model at a time of a keyframed clip.
#include "kinema/runtime/clip.h"

#include <gtest/gtest.h>

#include "kinema/runtime/pose_at.h"

using namespace kinema;

namespace {

Track track(int bone, std::vector<Keyframe> keys, Interpolation interpolation = Interpolation::Linear) {
  Track t;
  t.bone = bone;
  t.interpolation = interpolation;
  t.keys = std::move(keys);
  return t;
}

// Two unit bones on +x; bone 1 starts from (1, 0, 0) and already has a pose of its own.
Model two_bone_model() {
  Model m;
  m.skeleton.resize(2);
  m.skeleton[0].length = 1;
  m.skeleton[1].parent = 0;
  m.skeleton[1].length = 1;
  m.skeleton[1].rest_T = Eigen::Translation3d(1, 0, 0);
  m.skeleton[1].xzx = Eigen::Vector3d(0, 90, 0);
  Clip clip;
  clip.name = "bend";
  clip.tracks.push_back(track(0, {{1.0, Eigen::Vector3d::Zero()}, {3.0, Eigen::Vector3d(0, 90, 0)}}));
  m.clips.push_back(clip);
  return m;
}

}  // namespace

TEST(Clip, SpansTheEarliestToTheLatestKeyOfAnyTrack) {
  Clip clip;
  clip.tracks.push_back(track(0, {{0.5, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d::Zero()}}));
  clip.tracks.push_back(track(1, {{-1.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d::Zero()}}));
  clip.tracks.push_back(track(2, {}));
  EXPECT_EQ(clip.start(), -1.0);
  EXPECT_EQ(clip.end(), 2.0);
  EXPECT_EQ(clip.duration(), 3.0);
}

TEST(Clip, WithoutKeysSpansNothing) {
  Clip clip;
  clip.tracks.push_back(track(0, {}));
  EXPECT_EQ(clip.start(), 0.0);
  EXPECT_EQ(clip.end(), 0.0);
}

TEST(Clip, TransformClipUsesTheAnimationsRange) {
  auto animation = std::make_shared<TransformAnimation>();
  animation->start = 0.25;
  animation->end = 4.0;
  Clip clip;
  clip.transforms = animation;
  EXPECT_EQ(clip.start(), 0.25);
  EXPECT_EQ(clip.duration(), 3.75);
}

TEST(PoseAt, TrackedBoneTakesTheTracksAngles) {
  // Halfway through the linear key pair: bend 45°.
  Skeleton posed;
  Transforms T;
  pose_at(two_bone_model(), 0, 2.0, posed, T);
  EXPECT_LT((posed[0].xzx - Eigen::Vector3d(0, 45, 0)).norm(), 1e-12);
  const double h = std::sqrt(0.5);
  EXPECT_LT((T[0] * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(h, h, 0)).norm(), 1e-12);
}

TEST(PoseAt, UntrackedBoneKeepsItsOwnAngles) {
  Skeleton posed;
  Transforms T;
  pose_at(two_bone_model(), 0, 3.0, posed, T);
  EXPECT_EQ(posed[1].xzx, Eigen::Vector3d(0, 90, 0));
  // Both bent 90°: the child's tip (2, 0, 0) lands on (−1, 1, 0).
  EXPECT_LT((T[1] * Eigen::Vector3d(2, 0, 0) - Eigen::Vector3d(-1, 1, 0)).norm(), 1e-12);
}

TEST(PoseAt, ClampsToTheTracksKeys) {
  Skeleton posed;
  Transforms T;
  pose_at(two_bone_model(), 0, -5.0, posed, T);
  EXPECT_EQ(posed[0].xzx, Eigen::Vector3d::Zero());
  pose_at(two_bone_model(), 0, 50.0, posed, T);
  EXPECT_EQ(posed[0].xzx, Eigen::Vector3d(0, 90, 0));
}

TEST(PoseAt, NoClipUsesTheSkeletonsAngles) {
  Skeleton posed;
  Transforms T;
  pose_at(two_bone_model(), -1, 2.0, posed, T);
  EXPECT_EQ(posed[0].xzx, Eigen::Vector3d::Zero());
  EXPECT_TRUE(T[0].matrix().isIdentity(1e-15));
  EXPECT_LT((T[1] * Eigen::Vector3d(2, 0, 0) - Eigen::Vector3d(1, 1, 0)).norm(), 1e-12);
}

TEST(PoseAt, EmptyTrackLeavesTheBoneAlone) {
  Model m = two_bone_model();
  m.clips[0].tracks.push_back(track(1, {}));
  Skeleton posed;
  Transforms T;
  pose_at(m, 0, 2.0, posed, T);
  EXPECT_EQ(posed[1].xzx, Eigen::Vector3d(0, 90, 0));
}

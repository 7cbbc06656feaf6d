// Clip time ranges, and posing a model at a time of a keyframed clip.
#include "kinema/runtime/clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "kinema/runtime/forward_kinematics.h"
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

namespace {

// Two nodes, each a joint: the root turns about z over [0, 1] s and moves along
// x; the child sits one unit along x and scales by s(t) = 1 − t.
std::shared_ptr<TransformAnimation> turning_and_shrinking_animation() {
  auto a = std::make_shared<TransformAnimation>();
  a->node_parent = {-1, 0};
  a->node_rest.resize(2);
  a->node_rest[1].translation = Eigen::Vector3d(1, 0, 0);
  a->node_matrix.assign(2, Eigen::Affine3d::Identity());
  a->node_has_matrix.assign(2, 0);
  TransformChannel turn;
  turn.node = 0;
  turn.path = TransformChannel::Path::Rotation;
  turn.times = {0.0, 1.0};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  turn.values = {0, 0, 0, 1, q.x(), q.y(), q.z(), q.w()};
  TransformChannel move;
  move.node = 0;
  move.times = {0.0, 1.0};
  move.values = {0, 0, 0, 2, 0, 0};
  TransformChannel shrink;
  shrink.node = 1;
  shrink.path = TransformChannel::Path::Scale;
  shrink.times = {0.0, 1.0};
  shrink.values = {1, 1, 1, 0, 0, 0};
  a->channels = {turn, move, shrink};
  a->bone_node = {0, 1};
  // Bind: root at the origin, child at (1, 0, 0).
  a->inverse_bind = {Eigen::Affine3d::Identity(), Eigen::Affine3d(Eigen::Translation3d(-1, 0, 0))};
  a->end = 1.0;
  prepare_transform_animation("test", *a);
  return a;
}

Skeleton two_joints() {
  Skeleton skeleton(2);
  skeleton[0].length = skeleton[1].length = 1;
  skeleton[1].parent = 0;
  skeleton[1].rest_T = Eigen::Translation3d(1, 0, 0);
  return skeleton;
}

}  // namespace

TEST(ApplyClip, AGltfClipsMotionReproducesItsSampledPose) {
  Clip clip;
  clip.transforms = turning_and_shrinking_animation();
  for (const double t : {0.0, 0.25, 0.5, 0.9}) {
    Skeleton skeleton = two_joints();
    apply_clip(clip, t, skeleton);
    Transforms T, exact;
    forward_kinematics(skeleton, T);
    sample_transform_animation(*clip.transforms, t, exact);
    for (int b = 0; b < 2; ++b) EXPECT_LT((T[b].matrix() - exact[b].matrix()).norm(), 1e-14) << "t " << t << " bone " << b;
  }
}

TEST(ApplyClip, AJointScaledToZeroStillPassesItsMotionOn) {
  // At t = 1 the child's scale is 0: its pose is singular, its motion is not.
  Clip clip;
  clip.transforms = turning_and_shrinking_animation();
  Skeleton skeleton = two_joints();
  apply_clip(clip, 1.0, skeleton);
  EXPECT_TRUE(skeleton[1].motion.matrix().allFinite());
  Transforms T;
  forward_kinematics(skeleton, T);
  // The child's rest point (1, 0, 0) collapses onto its joint, at the root's tip turned 90°: (2, 1, 0).
  EXPECT_LT((T[1] * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
  EXPECT_LT((T[1] * Eigen::Vector3d(1.5, 0.5, 0) - Eigen::Vector3d(2, 1, 0)).norm(), 1e-12);
}

TEST(ApplyClip, AnglesTurnABoneOnTopOfTheClipsMotion) {
  // At t = 0.5 the root is at (1, 0, 0) turned 45°; bending the child 90° more
  // points it at 135°, from the root's tip at (1 + cos 45°, sin 45°, 0).
  Clip clip;
  clip.transforms = turning_and_shrinking_animation();
  clip.tracks.push_back(track(1, {{0.0, Eigen::Vector3d(0, 90, 0)}}));
  Skeleton skeleton = two_joints();
  apply_clip(clip, 0.5, skeleton);
  Transforms T;
  forward_kinematics(skeleton, T);
  const double c = std::sqrt(0.5);
  const Eigen::Vector3d joint(1 + c, c, 0);
  EXPECT_LT((T[1] * Eigen::Vector3d(1, 0, 0) - joint).norm(), 1e-12);
  // The tip, one unit out at half scale: 0.5 along 135°.
  EXPECT_LT((T[1] * Eigen::Vector3d(2, 0, 0) - (joint + 0.5 * Eigen::Vector3d(-c, c, 0))).norm(), 1e-12);
  // The root is untouched by the child's angles.
  Transforms root_only;
  Skeleton plain = two_joints();
  apply_clip(Clip{"", {}, clip.transforms, 0.0, {}}, 0.5, plain);
  forward_kinematics(plain, root_only);
  EXPECT_EQ(T[0].matrix(), root_only[0].matrix());
}

TEST(ApplyClip, ACourseClipLeavesMotionTheIdentity) {
  Model m = two_bone_model();
  m.skeleton[0].motion = Eigen::Translation3d(5, 0, 0);  // a stale motion from a glTF clip
  apply_clip(m.clips[0], 2.0, m.skeleton);
  EXPECT_TRUE(m.skeleton[0].motion.matrix().isIdentity(0));
}

#include "editor/bake_clip.h"

#include <gtest/gtest.h>

#include <random>

#include "kinema/offline/load_model.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/transform_animation.h"
#include "test_assets.h"

using namespace kinema;
using namespace kinema::editor;

TEST(RotationToXzx, RecoversAnglesThatRebuildTheSameRotation) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d xzx(angle(random), angle(random), angle(random));
    const Eigen::Matrix3d R = euler_angles_to_transform(xzx).linear();
    const Eigen::Vector3d back = rotation_to_xzx(R, Eigen::Vector3d::Zero());
    EXPECT_LT((euler_angles_to_transform(back).linear() - R).norm(), 1e-9) << xzx.transpose();
  }
}

TEST(RotationToXzx, StaysNearThePreviousKeyAcrossTheHalfTurn) {
  // Twist 179° then 181°: the second must come out as 181°, not −179°.
  const Eigen::Vector3d previous(179, 30, 0);
  const Eigen::Matrix3d R = euler_angles_to_transform(Eigen::Vector3d(181, 30, 0)).linear();
  const Eigen::Vector3d back = rotation_to_xzx(R, previous);
  EXPECT_NEAR(back[0], 181.0, 1e-9);
  EXPECT_NEAR(back[1], 30.0, 1e-9);
}

TEST(RotationToXzx, HandlesTheStraightBendGimbal) {
  const Eigen::Matrix3d R = euler_angles_to_transform(Eigen::Vector3d(20, 0, 15)).linear();
  const Eigen::Vector3d back = rotation_to_xzx(R, Eigen::Vector3d(20, 0, 0));
  EXPECT_LT((euler_angles_to_transform(back).linear() - R).norm(), 1e-9);
  EXPECT_NEAR(back[0], 20.0, 1e-9);
}

TEST(BakeClip, BakedKeysReplayTheRotationsOfAGltfClip) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  const Model rig = load_model(path);
  ASSERT_FALSE(rig.clips.empty());
  const std::vector<Track> tracks = bake_clip(rig, 0, 60.0);
  const TransformAnimation& animation = *rig.clips[0].transforms;
  // At a sample time the baked angles rebuild each bone's rotation relative to
  // its parent, up to the float precision of the file's matrices (~1e-6).
  const double t = tracks[0].keys[10].first;
  Transforms clip_T, baked_T;
  sample_transform_animation(animation, animation.start + t, clip_T);
  Skeleton posed = rig.skeleton;
  for (const Track& track : tracks) posed[track.bone].xzx = sample_track(track, t);
  forward_kinematics(posed, baked_T);
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const int p = posed[i].parent;
    const Eigen::Matrix3d clip_local = ((p >= 0 ? clip_T[p].inverse() : Eigen::Affine3d::Identity()) * clip_T[i]).linear();
    const Eigen::Matrix3d baked_local = ((p >= 0 ? baked_T[p].inverse() : Eigen::Affine3d::Identity()) * baked_T[i]).linear();
    EXPECT_LT((clip_local - baked_local).norm(), 1e-5) << "bone " << i;
  }
}

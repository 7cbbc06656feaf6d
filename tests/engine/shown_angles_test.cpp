// The angles the curve view shows (shown_angles.h, xzx_angles_near.h):
//   - xzx_angles_near gives back a rotation's angles, the equivalent triple
//     nearest the one asked for, and keeps the first twist where the bend is 0
//     or 180
//   - without a file's motion the curves are the keys' own angles
//   - on mocap read from a BVH file (bvh_walk.h) and baked, the curves show
//     the motion the bone plays, continuously, and a key given the angles
//     that show a new value shows it there while the pose changes only
//     between that key's neighbours
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>

#include "bvh_walk.h"
#include "kinema/document/bake_clip.h"
#include "kinema/document/shown_angles.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/xzx_angles_near.h"
#include "test_assets.h"

using namespace kinema;

namespace {

Eigen::Matrix3d rotation(const Eigen::Vector3d& xzx) { return euler_angles_to_transform(xzx).linear(); }

// The BVH walk opened as a document, its clip baked into keys.
Document baked_walk() {
  const std::string path = kinema_test::scratch_dir("shown_angles") + "/walk.bvh";
  std::ofstream(path) << bvh_walk::bvh_text();
  Document doc = make_document(std::make_shared<const Model>(load_model(path)));
  doc.state.clip().tracks = bake_clip(doc, doc.state.current);
  return doc;
}

// Every bone's pose transform at time t of the current clip.
Transforms pose(Document doc, double t) {
  doc.time = t;
  Skeleton skeleton;
  Transforms T;
  shown_pose(doc, skeleton, T);
  return T;
}

}  // namespace

TEST(XzxAnglesNear, GivesBackTheAnglesOfARotationAndTheEquivalentTripleNearestTheOneAsked) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> twist(-179, 179), bend(5, 175);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a(twist(random), bend(random), twist(random));
    const Eigen::Matrix3d R = rotation(a);
    EXPECT_LT((xzx_angles_near(R, a) - a).norm(), 1e-9) << a.transpose();
    const Eigen::Vector3d turned = a + Eigen::Vector3d(360, -360, 720);
    EXPECT_LT((xzx_angles_near(R, turned + Eigen::Vector3d(20, -10, 15)) - turned).norm(), 1e-9);
    const Eigen::Vector3d other(a[0] + 180, -a[1], a[2] + 180);  // the same rotation
    EXPECT_LT((rotation(other) - R).norm(), 1e-12);
    EXPECT_LT((xzx_angles_near(R, other + Eigen::Vector3d(5, 5, -5)) - other).norm(), 1e-9);
  }
}

TEST(XzxAnglesNear, AtABendOfZeroOr180KeepsTheFirstTwistAsked) {
  for (const double bend : {0.0, 180.0}) {
    const Eigen::Matrix3d R = rotation(Eigen::Vector3d(30, bend, 50));
    const Eigen::Vector3d found = xzx_angles_near(R, Eigen::Vector3d(10, bend, 0));
    EXPECT_NEAR(found[0], 10, 1e-9) << "bend " << bend;
    EXPECT_NEAR(found[1], bend, 1e-9);
    EXPECT_LT((rotation(found) - R).norm(), 1e-12) << "bend " << bend << ": " << found.transpose();
  }
}

TEST(ShownAngles, WithoutAFilesMotionTheCurvesAreTheKeysOwnAngles) {
  Document doc = make_document(std::make_shared<const Model>(load_model(kinema_test::source_path("assets/default/figure.json"))));
  const Track& track = doc.state.clip().tracks.front();
  const ShownAngles shown(doc, doc.state.current, track.bone);
  EXPECT_FALSE(shown.has_source());
  std::vector<double> times;
  for (int i = 0; i <= 50; ++i) times.push_back(doc.state.clip().length * i / 50);
  const std::vector<Eigen::Vector3d> curve = shown.curve(times);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(curve[i], sample_track(track, times[i])) << "t " << times[i];
  const Eigen::Vector3d wanted(12, -34, 56);
  EXPECT_EQ(shown.key_angles(track.keys[0].first, wanted, track.keys[0].second), wanted);
}

TEST(ShownAngles, MocapCurvesShowTheRotationEachBonePlaysWithoutJumps) {
  const Document doc = baked_walk();
  const double length = doc.state.clip().length;
  ASSERT_GT(length, 0.1);
  std::vector<double> times;
  for (int i = 0; i <= 400; ++i) times.push_back(length * i / 400);
  int moved = 0;
  for (const Track& track : doc.state.clip().tracks) {
    const ShownAngles shown(doc, doc.state.current, track.bone);
    ASSERT_TRUE(shown.has_source());
    const std::vector<Eigen::Vector3d> curve = shown.curve(times);
    const Bone& rest = doc.state.skeleton[track.bone];
    const Eigen::Matrix3d Q = rest.rest_T.rotation();
    double spread = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      // The bone's rotation relative to its parent's pose, as it plays.
      const Transforms T = pose(doc, times[i]);
      const Eigen::Matrix3d parent = rest.parent < 0 ? Eigen::Matrix3d::Identity() : T[rest.parent].rotation();
      const Eigen::Matrix3d played = Q.transpose() * parent.transpose() * T[track.bone].rotation() * Q;
      ASSERT_LT((rotation(curve[i]) - played).norm(), 1e-9) << "bone " << track.bone << " t " << times[i];
      if (i > 0) {
        EXPECT_LT((curve[i] - curve[i - 1]).cwiseAbs().maxCoeff(), 15.0)
            << "bone " << track.bone << " jumps at t " << times[i] << ": " << curve[i - 1].transpose() << " to "
            << curve[i].transpose();
      }
      spread = std::max(spread, (curve[i] - curve[0]).norm());
    }
    moved += spread > 5.0;
  }
  EXPECT_GE(moved, 4) << "the walk's joints turn by tens of degrees: the curves are not flat";
}

TEST(ShownAngles, AKeyGivenTheAnglesThatShowAValueShowsItAndThePoseChangesOnlyBesideIt) {
  Document doc = baked_walk();
  Track* track = nullptr;
  for (Track& candidate : doc.state.clip().tracks)
    if (doc.state.skeleton[candidate.bone].parent >= 0 && candidate.keys.size() >= 5) track = &candidate;
  ASSERT_NE(track, nullptr);
  const Document unedited = doc;
  const double before = track->keys[1].first, at = track->keys[2].first, after = track->keys[3].first;
  const ShownAngles shown(doc, doc.state.current, track->bone);
  const Eigen::Vector3d was = shown.curve({at})[0];
  const Eigen::Vector3d wanted = was + Eigen::Vector3d(0, 12, 0);  // 12 degrees more bend
  track->keys[2].second = shown.key_angles(at, wanted, track->keys[2].second);

  const ShownAngles edited(doc, doc.state.current, track->bone);
  EXPECT_LT((edited.curve({at})[0] - wanted).norm(), 1e-9) << "the key shows the value it was given";
  const double length = doc.state.clip().length;
  for (int i = 0; i <= 200; ++i) {
    const double t = length * i / 200;
    const Transforms a = pose(unedited, t), b = pose(doc, t);
    double moved = 0;
    for (std::size_t j = 0; j < a.size(); ++j) moved = std::max(moved, (a[j].matrix() - b[j].matrix()).norm());
    if (t <= before || t >= after) {
      EXPECT_LT(moved, 1e-12) << "t " << t << ", outside the edited key's neighbours";
    } else if (std::abs(t - at) < 1e-3) {
      EXPECT_GT(moved, 0.1) << "t " << t;
    }
  }
}

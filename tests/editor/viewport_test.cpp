#include <gtest/gtest.h>

#include "editor/viewport/camera.h"
#include "editor/viewport/picking.h"
#include "editor/script/script.h"
#include "editor_test_rig.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"

using namespace kinema;
using namespace kinema::editor;

namespace {

const ViewRect kRect{1280, 800, 330, 20, 1280, 526};

}  // namespace

TEST(Camera, APixelsRayPassesThroughThePointsThatProjectToIt) {
  Camera camera;
  camera.target = Eigen::Vector3d(0.5, 1, -2);
  const Eigen::Vector3d p(1.2, 0.7, -1.5);
  Eigen::Vector2d px;
  ASSERT_TRUE(project_to_pixel(camera, kRect, p, px));
  Eigen::Vector3d origin, direction;
  pixel_ray(camera, kRect, px.x(), px.y(), origin, direction);
  // Distance from p to the ray.
  const Eigen::Vector3d w = p - origin;
  EXPECT_LT((w - w.dot(direction) * direction).norm(), 1e-9);
}

TEST(Camera, TheTargetShowsAtTheCentreOfTheVisibleRegion) {
  Camera camera;
  camera.target = Eigen::Vector3d(3, -1, 2);
  Eigen::Vector2d px;
  ASSERT_TRUE(project_to_pixel(camera, kRect, camera.target, px));
  EXPECT_NEAR(px.x(), 0.5 * (330 + 1280), 1e-9);
  EXPECT_NEAR(px.y(), 0.5 * (20 + 526), 1e-9);
}

TEST(Camera, DraggingOnTheViewPlaneKeepsTheAnchorsDepth) {
  Camera camera;
  const Eigen::Vector3d anchor(0.2, 0.4, 0.1);
  const Eigen::Vector3d moved = drag_on_view_plane(camera, kRect, 700, 300, anchor);
  const Eigen::Vector3d forward = (camera.target - camera_eye(camera)).normalized();
  EXPECT_NEAR((moved - anchor).dot(forward), 0.0, 1e-9);
  Eigen::Vector2d px;
  ASSERT_TRUE(project_to_pixel(camera, kRect, moved, px));
  EXPECT_NEAR(px.x(), 700, 1e-6);
  EXPECT_NEAR(px.y(), 300, 1e-6);
}

TEST(Picking, ARayThroughABoneSelectsIt) {
  const auto rig = kinema_test::chain_rig();
  Transforms T;
  forward_kinematics(rig->skeleton, T);
  // Straight down onto the middle of bone 1 (x from 1 to 2).
  EXPECT_EQ(pick_bone(rig->skeleton, T, Eigen::Vector3d(1.5, 5, 0), Eigen::Vector3d(0, -1, 0)), 1);
  // Past the bones' waists: nothing.
  EXPECT_EQ(pick_bone(rig->skeleton, T, Eigen::Vector3d(1.5, 5, 0.5), Eigen::Vector3d(0, -1, 0)), -1);
}

TEST(Picking, TheNearestBoneAlongTheRayWins) {
  const auto rig = kinema_test::chain_rig();
  Transforms T;
  forward_kinematics(rig->skeleton, T);
  // Along the chain from beyond its tip: bone 2 is met first.
  EXPECT_EQ(pick_bone(rig->skeleton, T, Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(-1, 0, 0)), 2);
}

TEST(Script, RejectsAnUnknownActionNamingItsLine) {
  try {
    parse_script("wait-frames 2\n# comment\nfly-away\n", "s.txt");
    ADD_FAILURE() << "accepted an unknown action";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "s.txt");
    EXPECT_EQ(e.place(), "line 3");
  }
}

TEST(Script, RejectsABadNumberBeforeRunning) {
  EXPECT_THROW(parse_script("scrub soon\n", "s.txt"), Error);
  EXPECT_THROW(parse_script("set-angles 1 2 3\n", "s.txt"), Error);
  EXPECT_EQ(parse_script("set-angles 1 2 3 4\n\n", "s.txt").size(), 1u);
}

TEST(Script, RunsActionsAndWaitsFrameByFrame) {
  Session session(make_document(kinema_test::chain_rig()));
  ScriptRunner runner(parse_script("set-angles 1 0 45 0\nwait-frames 2\nkey-all\n", "s.txt"), "s.txt");
  runner.frame(session, {});
  EXPECT_EQ(session.doc.state.skeleton[1].xzx[1], 45.0);
  EXPECT_TRUE(session.doc.state.clip().tracks.empty());
  runner.frame(session, {});
  runner.frame(session, {});
  EXPECT_TRUE(session.doc.state.clip().tracks.empty());
  runner.frame(session, {});
  EXPECT_EQ(session.doc.state.clip().tracks.size(), 3u);
  EXPECT_TRUE(runner.done());
}

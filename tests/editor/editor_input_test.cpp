// The real editor under real X input (editor_harness.h): scrubbing, IK drags
// (a target, a rotation ring, a pole) and limits typed into the panel, each
// checked against the engine.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "editor_harness.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/transformed_tips.h"

using kinema_test::Editor;
using kinema_test::ruler_x;
using kinema_test::ruler_y;

namespace {

void expect_clean_exit(Editor& editor) {
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  const nlohmann::json s = editor.state();
  EXPECT_EQ(s["validation_messages"], 0) << editor.log();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
}

}  // namespace

TEST(EditorWindow, ScrubbingTheRulerShowsTheEnginesPoseAtThatTime) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  START_EDITOR(editor, rig, kinema_test::scratch_dir("editor_scrub"));
  nlohmann::json s = editor.state();
  const double y = ruler_y(s);
  editor.drag(ruler_x(s, 0.5), y, ruler_x(s, 2.5), y);
  s = editor.state();
  const double t = s["time"];
  EXPECT_NEAR(t, 2.5, 6.0 / 600) << "the playhead follows the mouse to within a pixel or so";
  // The engine's own pose of the rig's clip at that time, by pose_at.
  const kinema::Model model = kinema::load_model(rig);
  kinema::Skeleton posed;
  kinema::Transforms T;
  kinema::pose_at(model, 0, t, posed, T);
  for (std::size_t i = 0; i < model.skeleton.size(); ++i) {
    const Eigen::Vector3d expected = T[i] * kinema::rest_tip(model.skeleton[i]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s["tips"][i][c].get<double>(), expected[c], 1e-9) << "bone " << i;
  }
  expect_clean_exit(editor);
}

TEST(EditorWindow, DraggingAnIkTargetBringsTheTipThereWithinTheLimits) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_ik_drag");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 4\nadd-target 4\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  const double x = s["targets"][0]["pixel"][0], y = s["targets"][0]["pixel"][1];
  editor.drag(x, y, x - 40, y + 25, 8);
  editor.wait_frames(2);
  s = editor.state();
  const auto& target = s["targets"][0];
  const Eigen::Vector3d goal(target["position"][0], target["position"][1], target["position"][2]);
  const Eigen::Vector3d tip(target["tip"][0], target["tip"][1], target["tip"][2]);
  EXPECT_LT((goal - tip).norm(), 1e-3) << "a small drag stays within the lamp's reach";
  const auto& bones = s["document"]["bones"];
  for (std::size_t b = 0; b < bones.size(); ++b)
    for (int a = 0; a < 3; ++a) {
      const double angle = s["angles"][b][a];
      if (!bones[b]["xzx_min"][a].is_null()) {
        EXPECT_GE(angle, bones[b]["xzx_min"][a].get<double>()) << b;
      }
      if (!bones[b]["xzx_max"][a].is_null()) {
        EXPECT_LE(angle, bones[b]["xzx_max"][a].get<double>()) << b;
      }
    }
  EXPECT_EQ(s["undo_depth"], 2) << "adding the target, then the whole drag as one step";
  expect_clean_exit(editor);
}

TEST(EditorWindow, ALimitTypedIntoThePanelClampsThePose) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_limits");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 2\nset-angles 2 0 40 0\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  double x, y;
  ASSERT_TRUE(editor.centre("limits.max.1", x, y));
  editor.click(x, y);
  editor.key("ctrl+a");
  editor.type("10");
  editor.key("Return");
  const nlohmann::json s = editor.state();
  EXPECT_EQ(s["document"]["bones"][2]["xzx_max"][1], 10.0);
  EXPECT_EQ(s["angles"][2][1], 10.0) << "the 40 degree bend is clamped to the new maximum";
  expect_clean_exit(editor);
}

TEST(EditorWindow, ResizingTheWindowRecreatesTheSwapchainAtTheNewSize) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  START_EDITOR(editor, rig, kinema_test::scratch_dir("editor_resize"));
  editor.xdotool("windowsize " + editor.window() + " 900 640");
  editor.wait_frames(4);
  nlohmann::json s = editor.state();
  EXPECT_EQ(s["window"]["width"], 900.0);
  EXPECT_EQ(s["window"]["height"], 640.0);
  editor.xdotool("windowsize " + editor.window() + " 1280 800");
  editor.wait_frames(4);
  s = editor.state();
  EXPECT_EQ(s["window"]["width"], 1280.0);
  expect_clean_exit(editor);
}

namespace {

Eigen::Vector3d vec3(const nlohmann::json& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Quaterniond quat(const nlohmann::json& wxyz) {
  return Eigen::Quaterniond(wxyz[0].get<double>(), wxyz[1].get<double>(), wxyz[2].get<double>(),
                            wxyz[3].get<double>());
}

double degrees_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / M_PI;
}

}  // namespace

TEST(EditorWindow, DraggingARotationRingTurnsTheBonesFrameAboutThatAxis) {
  // The robot arm's last bone twists freely about its own axis, the x ring of
  // a goal frame taken from the bone: a turn on that ring is reachable exactly.
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("editor_ring_drag");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 6\nadd-target 6\norient-target 0 on\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  const auto& before = s["targets"][0];
  ASSERT_TRUE(before["orientation"].is_array());
  const Eigen::Quaterniond start = quat(before["orientation"]);
  const Eigen::Vector2d centre(before["pixel"][0], before["pixel"][1]);
  const Eigen::Vector2d grab(before["ring_pixels"][0][0], before["ring_pixels"][0][1]);
  // Sweep 50° around the target's pixel.
  const Eigen::Vector2d to = centre + Eigen::Rotation2Dd(50.0 * M_PI / 180.0) * (grab - centre);
  const int undo_before = s["undo_depth"];
  editor.drag(grab.x(), grab.y(), to.x(), to.y(), 8);
  editor.wait_frames(2);
  s = editor.state();
  const auto& after = s["targets"][0];
  const Eigen::Quaterniond goal = quat(after["orientation"]);
  // The mouse presses and moves on whole pixels: the angle it swept around the target.
  const Eigen::Vector2d pressed = grab.array().round(), released = to.array().round();
  const Eigen::Vector2d a = pressed - centre, b = released - centre;
  const double swept = std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b))) * 180.0 / M_PI;
  ASSERT_NEAR(swept, 50.0, 5.0);
  EXPECT_NEAR(degrees_between(start, goal), swept, 0.1) << "the goal frame turned by the swept angle";
  // About the ring's axis: the start frame's x, which the turn keeps.
  EXPECT_LT(((goal * Eigen::Vector3d::UnitX()) - (start * Eigen::Vector3d::UnitX())).norm(), 1e-6);
  EXPECT_LT(degrees_between(goal, quat(after["frame"])), 0.01) << "the bone's frame follows the goal";
  EXPECT_LT(after["gap"].get<double>(), 1e-6) << "and its tip stays on the target";
  EXPECT_EQ(s["undo_depth"], undo_before + 1) << "the ring drag is one undo step";
  expect_clean_exit(editor);
}

TEST(EditorWindow, DraggingAPoleSwingsTheLimbToThePolesSide) {
  // RiggedSimple: two free joints. Bend the lower bone so that the limb has a
  // bend plane, pin its tip with a target, give it a pole (placed on the side
  // the limb bends to), then drag the pole halfway to the root–tip line on
  // screen: it turns about that line, and the elbow follows it round.
  REQUIRE_SHARED_ASSET(rig, "gltf/RiggedSimple/RiggedSimple.gltf");
  const std::string dir = kinema_test::scratch_dir("editor_pole_drag");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "set-angles 1 0 60 0\nwait-frames 1\nselect 1\nadd-target 1\npole-target 0 on\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  const nlohmann::json before = s["targets"][0];
  ASSERT_TRUE(before["pole"].is_array()) << s["messages"].dump();
  const Eigen::Vector2d pole_px(before["pole_pixel"][0], before["pole_pixel"][1]);
  const Eigen::Vector2d root_px(before["root_pixel"][0], before["root_pixel"][1]);
  const Eigen::Vector2d tip_px(before["pixel"][0], before["pixel"][1]);
  // Halfway from the pole's pixel to the root–tip line.
  const Eigen::Vector2d line = (tip_px - root_px).normalized();
  const Eigen::Vector2d offset = pole_px - root_px;
  const Eigen::Vector2d to = pole_px - 0.5 * (offset - line * line.dot(offset));
  ASSERT_GT((to - pole_px).norm(), 20.0) << "the pole must be off the line on screen";
  const int undo_before = s["undo_depth"];
  editor.drag(pole_px.x(), pole_px.y(), to.x(), to.y(), 10);
  editor.wait_frames(2);
  s = editor.state();
  const nlohmann::json after = s["targets"][0];
  const Eigen::Vector3d pole = vec3(after["pole"]), root = vec3(after["root_joint"]),
                        middle = vec3(after["middle_joint"]), tip = vec3(after["tip"]);
  EXPECT_GT((pole - vec3(before["pole"])).norm(), 1e-3) << "the pole moved";
  EXPECT_LT(after["gap"].get<double>(), 1e-4) << "the tip stays on its target";
  // Seen along the root–tip line: the middle joint towards the pole, and turned
  // from where it was.
  const Eigen::Vector3d u = (tip - root).normalized();
  auto across = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - u * u.dot(v)); };
  auto degrees = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
  };
  const Eigen::Vector3d m = across(middle - root);
  EXPECT_LT(degrees(m, across(pole - root)), 1.0)
      << "middle joint within 1 degree of the plane of root, target and pole, on its side";
  EXPECT_GT(degrees(m, across(vec3(before["middle_joint"]) - root)), 5.0) << "the limb swung";
  EXPECT_EQ(s["undo_depth"], undo_before + 1) << "the pole drag is one undo step";
  expect_clean_exit(editor);
}

// Each of these widgets executes a command in the middle of drawing its panel,
// which replaces the document's targets, clips and tracks; the widgets drawn
// after it in the same frame once read the freed ones (a pin click crashed the
// soak; ASan showed the clip buttons and the interpolation combo doing the
// same). Each click must land its edit, and undo must give back the document.
TEST(EditorWindow, TheIkClipAndInterpolationWidgetsEditTheDocumentAndUndo) {
  const std::string dir = kinema_test::scratch_dir("editor_panel_edits");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 2\nwait-frames 1\n";
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), dir, {"--script", script});
  editor.wait_frames(3);
  const nlohmann::json opened = editor.state();
  ASSERT_EQ(opened["selected_bone"], 2) << opened["messages"].dump();
  auto click = [&](const std::string& widget) {
    double x = 0, y = 0;
    ASSERT_TRUE(editor.centre(widget, x, y)) << widget << " is not shown: " << editor.state()["ui"]["rects"].dump();
    editor.click(x, y);
    editor.wait_frames(2);
  };
  click("ik.add");
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["targets"].size(), 1u) << s["messages"].dump();
  click("ik.pin.0");
  EXPECT_EQ(editor.state()["targets"][0]["pinned"], true);
  click("ik.orient.0");
  EXPECT_FALSE(editor.state()["targets"][0]["orientation"].is_null());
  click("ik.pole.0");
  EXPECT_FALSE(editor.state()["targets"][0]["pole"].is_null());

  auto current_clip = [](const nlohmann::json& state) {
    return state["document"]["clips"][state["document"]["clip"].get<int>()];
  };
  auto bone_2_interpolation = [&] {
    const nlohmann::json clip = current_clip(editor.state());
    for (const auto& track : clip["tracks"])
      if (track["bone"] == 2) return track["interpolation"].get<std::string>();
    return std::string("no track");
  };
  ASSERT_EQ(bone_2_interpolation(), "catmull-rom");
  click("timeline.interpolation");
  click("timeline.interpolation.linear");
  EXPECT_EQ(bone_2_interpolation(), "linear");

  const std::size_t clips = opened["document"]["clips"].size();
  click("clip.add");
  EXPECT_EQ(editor.state()["document"]["clips"].size(), clips + 1);
  EXPECT_EQ(editor.state()["document"]["clips"][clips]["name"], "clip");
  click("clip.duplicate");
  EXPECT_EQ(editor.state()["document"]["clips"].size(), clips + 2);
  EXPECT_EQ(editor.state()["document"]["clips"][clips + 1]["name"], "clip 2");  // the copy of "clip"
  click("clip.delete");
  EXPECT_EQ(editor.state()["document"]["clips"].size(), clips + 1);

  s = editor.state();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
  const int steps = s["undo_depth"].get<int>() - opened["undo_depth"].get<int>();
  EXPECT_EQ(steps, 8) << "one undo step per click";
  for (int i = 0; i < steps; ++i) editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["document"]["clips"], opened["document"]["clips"]);
  EXPECT_EQ(s["document"]["ik_targets"], opened["document"]["ik_targets"]);
  expect_clean_exit(editor);
}

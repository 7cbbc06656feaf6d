// The real editor under real X input (editor_harness.h): scrubbing, IK drags
// and limits typed into the panel, each checked against the engine.
#include <gtest/gtest.h>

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

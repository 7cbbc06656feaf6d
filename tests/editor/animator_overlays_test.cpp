// Motion paths and onion skins in the real editor on the default figure:
// View menu clicks turn them on, the state dump shows the path (a point per
// frame, keys flagged, resampled on a key edit but not on a scrub) and the
// ghosts, and screenshots with them differ from those without.
#include <gtest/gtest.h>

#include <fstream>

#include "editor_harness.h"
#include "screenshot_pixels.h"

using kinema_test::Editor;

namespace {

std::string figure() { return kinema_test::source_path("assets/default/figure.json"); }

void click_menu_item(const Editor& editor, const std::string& item) {
  double x, y;
  ASSERT_TRUE(editor.centre("menu.view", x, y));
  editor.click(x, y);
  editor.wait_frames(2);
  ASSERT_TRUE(editor.centre(item, x, y)) << editor.state()["ui"]["rects"].dump();
  editor.click(x, y);
  editor.wait_frames(3);
}


std::vector<int> keyed_frames(const nlohmann::json& path) { return path["keyed"].get<std::vector<int>>(); }

}  // namespace

TEST(AnimatorOverlays, MotionPathOfTheSelectedBoneComesOnFromTheViewMenuAndFollowsItsKeys) {
  const std::string dir = kinema_test::scratch_dir("animator_paths");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 2\nwait-frames 1\n";
  START_EDITOR(editor, figure(), dir, {"--script", script});
  editor.wait_frames(3);
  EXPECT_TRUE(editor.state()["motion_paths"]["paths"].empty());

  click_menu_item(editor, "menu.view.motion_paths");
  nlohmann::json s = editor.state();
  EXPECT_EQ(s["document"]["display"]["motion_paths"], true);
  ASSERT_EQ(s["motion_paths"]["paths"].size(), 1u) << s["motion_paths"].dump();
  const nlohmann::json path = s["motion_paths"]["paths"][0];
  EXPECT_EQ(path["bone"], 2);
  const double length = s["ui"]["timeline_length"];
  EXPECT_EQ(path["points"], static_cast<int>(std::lround(length * 30)) + 1);  // frames + 1
  EXPECT_EQ(keyed_frames(path), (std::vector<int>{0, 30, 60, 90, 120}));
  // The first point is the bone's tip at 0 s, where the playhead stands.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(path["first"][c].get<double>(), s["tips"][2][c].get<double>(), 1e-9);
  const long samplings = s["motion_paths"]["samplings"];

  // Scrubbing does not resample; keying the bone at frame 3 does, and flags it.
  // (A held key repeats on a slow frame: the frame is read back, not assumed.)
  editor.key("Right");
  s = editor.state();
  const int frame = static_cast<int>(std::lround(s["time"].get<double>() * 30));
  ASSERT_GT(frame, 0);
  ASSERT_LT(frame, 30);
  EXPECT_EQ(s["motion_paths"]["samplings"], samplings);
  editor.key("i");
  s = editor.state();
  EXPECT_EQ(s["motion_paths"]["samplings"], samplings + 1);
  EXPECT_EQ(keyed_frames(s["motion_paths"]["paths"][0]), (std::vector<int>{0, frame, 30, 60, 90, 120}));

  click_menu_item(editor, "menu.view.motion_paths");
  EXPECT_TRUE(editor.state()["motion_paths"]["paths"].empty());
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(AnimatorOverlays, OnionSkinsComeOnFromTheViewMenuWithCountGhostsOnEachSide) {
  const std::string dir = kinema_test::scratch_dir("animator_onion");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "scrub 2\nwait-frames 1\n";
  START_EDITOR(editor, figure(), dir, {"--script", script});
  editor.wait_frames(3);
  EXPECT_TRUE(editor.state()["ghosts"].empty());
  click_menu_item(editor, "menu.view.onion_skins");
  editor.wait_frames(3);
  const nlohmann::json s = editor.state();
  const nlohmann::json onion = s["document"]["display"]["onion_skins"];
  EXPECT_EQ(onion["on"], true);
  const int count = onion["count"], step = onion["step"];
  ASSERT_EQ(s["ghosts"].size(), std::size_t(2 * count)) << s["ghosts"].dump();
  int before = 0;
  for (const auto& g : s["ghosts"]) {
    const double offset = g["distance"].get<int>() * step / 30.0;
    EXPECT_NEAR(g["time"].get<double>(), g["after"].get<bool>() ? 2 + offset : 2 - offset, 1e-9);
    before += !g["after"].get<bool>();
  }
  EXPECT_EQ(before, count);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(AnimatorOverlays, FramesWithGhostsOrAPathDifferFromTheSameFrameWithout) {
  const std::string dir = kinema_test::scratch_dir("animator_frames");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "display bones off\nscrub 2\nselect 7\nframe-all\nwait-frames 2\n"
                        << "screenshot " << dir << "/plain.png\nwait-frames 2\n"
                        << "display onion on\nwait-frames 2\nscreenshot " << dir << "/onion.png\nwait-frames 2\n"
                        << "display onion off\nwait-frames 2\nscreenshot " << dir << "/plain-again.png\nwait-frames 2\n"
                        << "display paths on\nwait-frames 2\nscreenshot " << dir << "/path.png\nwait-frames 2\n";
  START_EDITOR(editor, figure(), dir, {"--script", script});
  editor.wait_frames(20);
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
  EXPECT_EQ(kinema_test::differing_in_view(dir + "/plain.png", dir + "/plain-again.png", s["view_rect"]), 0);
  EXPECT_GT(kinema_test::differing_in_view(dir + "/plain.png", dir + "/onion.png", s["view_rect"]), 500);
  EXPECT_GT(kinema_test::differing_in_view(dir + "/plain.png", dir + "/path.png", s["view_rect"]), 80);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

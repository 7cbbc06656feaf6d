// The timeline's habits in the real editor under real X input
// (editor_harness.h): Up / Down jump between keys and Shift+Left / Right to
// the playback range's ends; a Ctrl-drag on the ruler sets the preview range
// and playback loops inside it; M adds a marker at the playhead, which a drag
// moves; autokey keys a slider's pose edit in one undo step.
#include <gtest/gtest.h>

#include "editor_harness.h"

using kinema_test::Editor;
using kinema_test::ruler_x;
using kinema_test::ruler_y;

namespace {

const nlohmann::json& current_clip(const nlohmann::json& s) {
  return s["document"]["clips"][s["document"]["clip"].get<int>()];
}

void expect_clean_exit(Editor& editor) {
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  const nlohmann::json s = editor.state();
  EXPECT_EQ(s["validation_messages"], 0) << editor.log();
}

}  // namespace

TEST(EditorTimeline, UpAndDownJumpToTheSelectedBonesNextAndPreviousKeys) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_key_jumps");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip habits 1\n"
                           "scrub 0.3\nset-angles 2 0 10 0\nselect 2\nkey-selected\n"
                           "scrub 0.9\nset-angles 2 0 30 0\nkey-selected\n"
                           "scrub 0.6\nset-angles 3 0 20 0\nselect 3\nkey-selected\n"
                           "select 2\nscrub 0\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  nlohmann::json s = editor.state();
  ASSERT_EQ(current_clip(s)["tracks"].size(), 2u) << s["messages"].dump();
  ASSERT_EQ(s["selected_bone"], 2);
  editor.key("Up");
  EXPECT_EQ(editor.state()["time"], 0.3);
  editor.key("Up");
  EXPECT_EQ(editor.state()["time"], 0.9) << "bone 3's key at 0.6 s is not the selected bone's";
  editor.key("Up");
  EXPECT_EQ(editor.state()["time"], 0.9) << "no key after the last: the playhead stays";
  editor.key("Down");
  EXPECT_EQ(editor.state()["time"], 0.3);

  // A bone without keys selected (a click on its row's name): every track's keys.
  s = editor.state();
  editor.click(s["ui"]["ruler_x0"].get<double>() - 60, s["ui"]["rows"]["0"].get<double>());
  ASSERT_EQ(editor.state()["selected_bone"], 0);
  editor.key("Up");
  EXPECT_EQ(editor.state()["time"], 0.6);

  // Shift+Right / Shift+Left go to the clip's ends (Up / Down did before).
  editor.key("shift+Right");
  EXPECT_EQ(editor.state()["time"], 1.0);
  editor.key("shift+Left");
  EXPECT_EQ(editor.state()["time"], 0.0);
  EXPECT_TRUE(editor.state()["messages"].empty()) << editor.state()["messages"].dump();
  expect_clean_exit(editor);
}

TEST(EditorTimeline, ACtrlDragOnTheRulerSetsThePreviewRangeAndPlaybackLoopsInsideIt) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_preview_range");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip habits 1\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  nlohmann::json s = editor.state();
  ASSERT_EQ(s["ui"]["timeline_length"], 1.0) << s["messages"].dump();
  const int undo_before = s["undo_depth"];
  const double y = ruler_y(s);
  editor.xdotool("keydown ctrl");
  editor.wait_frames(2);
  editor.drag(ruler_x(s, 0.3), y, ruler_x(s, 0.6), y);
  editor.xdotool("keyup ctrl");
  editor.wait_frames(2);
  s = editor.state();
  const nlohmann::json& preview = current_clip(s)["preview"];
  ASSERT_TRUE(preview.is_array()) << current_clip(s).dump();
  // Snapped to frames, within a pixel of where the mouse went.
  const double start = preview[0], end = preview[1];
  EXPECT_NEAR(start, 0.3, 1.5 / 30);
  EXPECT_NEAR(end, 0.6, 1.5 / 30);
  EXPECT_EQ(std::round(start * 30), start * 30);
  EXPECT_EQ(s["undo_depth"], undo_before + 1) << "the drag is one undo step";
  EXPECT_EQ(s["time"], 0.0) << "a Ctrl-drag sets the range and does not scrub";

  // Play: the playhead starts at the range's start and wraps inside it.
  editor.key("space");
  bool wrapped = false;
  double last = -1;
  for (int sample = 0; sample < 60; ++sample) {
    editor.wait_frames(1);
    s = editor.state();
    const double t = s["time"];
    EXPECT_GE(t, start);
    EXPECT_LE(t, end);
    wrapped |= last >= 0 && t < last;
    last = t;
  }
  EXPECT_TRUE(s["playing"].get<bool>());
  EXPECT_TRUE(wrapped) << "over 60 frames a 0.3 s range loops at least once";
  editor.key("space");

  // Its end typed into the transport.
  double x, fy;
  ASSERT_TRUE(editor.centre("timeline.preview.end", x, fy));
  editor.click(x, fy);
  editor.key("ctrl+a");
  editor.type("0.8");
  editor.key("Return");
  s = editor.state();
  EXPECT_EQ(current_clip(s)["preview"][0], start);
  EXPECT_EQ(current_clip(s)["preview"][1], 0.8);

  // Alt+P clears it; undo brings it back.
  editor.key("alt+p");
  EXPECT_TRUE(current_clip(editor.state())["preview"].is_null());
  editor.key("ctrl+z");
  EXPECT_EQ(current_clip(editor.state())["preview"][1], 0.8);
  EXPECT_TRUE(editor.state()["messages"].empty()) << editor.state()["messages"].dump();
  expect_clean_exit(editor);
}

TEST(EditorTimeline, MAddsAMarkerAtThePlayheadThatADragMoves) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_markers");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip habits 1\nscrub 0.4\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  editor.key("m");
  nlohmann::json s = editor.state();
  ASSERT_EQ(current_clip(s)["markers"].size(), 1u) << s["messages"].dump();
  EXPECT_EQ(current_clip(s)["markers"][0]["name"], "F_12");
  EXPECT_EQ(current_clip(s)["markers"][0]["t"], 0.4);
  editor.wait_frames(1);
  s = editor.state();
  double x, y;
  ASSERT_TRUE(editor.centre("timeline.marker.F_12", x, y)) << s["ui"]["rects"].dump();
  EXPECT_NEAR(x, ruler_x(s, 0.4), 1.0) << "drawn on the ruler at its time";
  const int undo_before = s["undo_depth"];
  editor.drag(x, y, ruler_x(s, 0.7), y);
  s = editor.state();
  EXPECT_NEAR(current_clip(s)["markers"][0]["t"].get<double>(), 0.7, 1.5 / 30);
  EXPECT_EQ(s["undo_depth"], undo_before + 1) << "the drag is one undo step";
  EXPECT_EQ(s["time"], 0.4) << "dragging a marker does not scrub";
  editor.key("m");
  EXPECT_EQ(current_clip(editor.state())["markers"].size(), 2u);
  EXPECT_EQ(current_clip(editor.state())["markers"][1]["name"], "F_12.2") << "a taken name gets a number";
  EXPECT_TRUE(editor.state()["messages"].empty()) << editor.state()["messages"].dump();
  expect_clean_exit(editor);
}

TEST(EditorTimeline, WithAutokeyOnASliderEditKeysItsBoneAtThePlayheadInOneUndoStep) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_autokey");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "add-clip habits 1\nselect 2\nscrub 0.5\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  double x, y;
  ASSERT_TRUE(editor.centre("timeline.autokey", x, y));
  editor.click(x, y);
  nlohmann::json s = editor.state();
  ASSERT_TRUE(s["document"]["playback"]["autokey"].get<bool>());
  ASSERT_TRUE(current_clip(s)["tracks"].empty());
  const nlohmann::json before = s["document"];
  const int undo_before = s["undo_depth"];
  ASSERT_TRUE(editor.centre("pose.slider.1", x, y));
  const auto& r = s["ui"]["rects"]["pose.slider.1"];
  editor.click(r[0].get<double>() + 0.75 * (r[2].get<double>() - r[0].get<double>()), y);
  s = editor.state();
  const nlohmann::json& tracks = current_clip(s)["tracks"];
  ASSERT_EQ(tracks.size(), 1u) << s["messages"].dump();
  EXPECT_EQ(tracks[0]["bone"], 2);
  ASSERT_EQ(tracks[0]["keys"].size(), 1u);
  EXPECT_EQ(tracks[0]["keys"][0]["t"], 0.5);
  const double bend = tracks[0]["keys"][0]["xzx"][1];
  EXPECT_GT(bend, 20.0);
  EXPECT_EQ(s["angles"][2][1], bend) << "the key holds the pose the slider gave";
  EXPECT_EQ(s["undo_depth"], undo_before + 1) << "the edit and its key are one undo step";
  editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["document"], before);
  expect_clean_exit(editor);
}

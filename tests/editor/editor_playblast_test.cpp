// Playblasts from the real editor: the script's `playblast PATH` and
// File > Playblast... under real X input render the current clip offscreen
// (the renderer `kinema render` uses) into a video that FFmpeg reads back with
// a frame per timeline frame, and a message names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "editor_harness.h"
#include "video_probe.h"

using kinema_test::Editor;

namespace {

// A half-second clip on the default scene in which the arm swings from
// +40 to -40 degrees: 16 frames at 30 fps, the first and last far apart.
const char* const kSwing =
    "add-clip swing 0.5\nset-angles 2 0 40 0\nkey-all\nscrub 0.5\nset-angles 2 0 -40 0\nkey-all\nscrub 0\n";

std::string scene() { return kinema_test::source_path("assets/default/figure.json"); }

void expect_swing(const std::string& path) {
  const auto video = kinema_test::decode_video(path);
  EXPECT_EQ(video.frames.size(), 16u) << path;
  EXPECT_EQ(video.width % 2, 0);
  EXPECT_EQ(video.height % 2, 0);
  EXPECT_GT(video.width, 400) << "the viewport's size";
  EXPECT_GT(kinema_test::mean_difference(video.frames.front(), video.frames.back()), 0.5) << "the arm swung";
}

}  // namespace

TEST(EditorWindow, ScriptPlayblastWritesTheClipAsAVideoAndSaysWhere) {
  const std::string dir = kinema_test::scratch_dir("editor_playblast_script");
  const std::string video = dir + "/swing.mp4", bad = dir + "/swing.avi";
  const std::string script = dir + "/script.txt";
  std::ofstream(script) << kSwing << "playblast " << video << "\nplayblast " << bad << "\nwait-frames 2\n";
  START_EDITOR(editor, scene(), dir, {"--script", script});
  for (int i = 0; i < 300 && editor.state()["messages"].size() < 2; ++i) editor.wait_frames(1);
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(kinema_test::has_message(s, "Playblast: " + video + " (16 frames")) << s["messages"].dump();
  EXPECT_TRUE(kinema_test::has_message(s, bad + ": unknown output")) << s["messages"].dump();
  EXPECT_FALSE(std::filesystem::exists(bad));
  expect_swing(video);
  const auto decoded = kinema_test::decode_video(video);
  EXPECT_DOUBLE_EQ(decoded.fps, 30.0);
  for (int k = 0; k < 2; ++k) editor.key("Return");  // dismisses the messages
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(EditorWindow, FilePlayblastByMenuWritesAGif) {
  const std::string dir = kinema_test::scratch_dir("editor_playblast_menu");
  const std::string script = dir + "/script.txt";
  std::ofstream(script) << kSwing;
  START_EDITOR(editor, scene(), dir, {"--script", script});
  editor.wait_frames(3);
  const std::string gif = dir + "/by-menu.gif";
  ASSERT_TRUE(editor.choose("menu.file", "menu.file.playblast")) << editor.state()["ui"]["rects"].dump();
  editor.wait_frames(2);
  double x, y;
  ASSERT_TRUE(editor.centre("playblast.path", x, y)) << "the prompt opened";
  editor.key("ctrl+a");
  editor.type(gif);
  editor.key("Return");
  for (int i = 0; i < 300 && editor.state()["messages"].empty(); ++i) editor.wait_frames(1);
  const nlohmann::json s = editor.state();
  EXPECT_TRUE(kinema_test::has_message(s, "Playblast: " + gif)) << s["messages"].dump();
  expect_swing(gif);
  EXPECT_NE(editor.log().find("] 16/16 frames"), std::string::npos) << "a progress bar on stderr:\n" << editor.log();
  editor.key("Return");  // dismisses the message
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

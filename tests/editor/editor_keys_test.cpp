// The real editor under real X input (editor_harness.h): keys inserted,
// retimed and deleted change playback as the engine says; undo is exact;
// save then reopen gives the same document.
#include <gtest/gtest.h>

#include "editor_harness.h"
#include "kinema/runtime/keyframes.h"

using kinema_test::Editor;
using kinema_test::ruler_x;
using kinema_test::ruler_y;

namespace {

void scrub_to(const Editor& editor, double t) {
  const nlohmann::json s = editor.state();
  editor.click(ruler_x(s, t), ruler_y(s));
}

// The tracks of the document's current clip.
const nlohmann::json& current_tracks(const nlohmann::json& s) {
  return s["document"]["clips"][s["document"]["clip"].get<int>()]["tracks"];
}

// The current clip's track of a bone as an engine track.
kinema::Track track_of(const nlohmann::json& s, int bone) {
  kinema::Track track;
  for (const auto& t : current_tracks(s))
    if (t["bone"] == bone) {
      track.bone = bone;
      kinema::parse_interpolation(t["interpolation"].get<std::string>(), track.interpolation);
      for (const auto& k : t["keys"])
        track.keys.push_back({k["t"].get<double>(), Eigen::Vector3d(k["xzx"][0], k["xzx"][1], k["xzx"][2])});
    }
  return track;
}

}  // namespace

TEST(EditorWindow, KeysInsertedMovedAndDeletedChangePlaybackAndUndoIsExact) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_keys");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "select 2\nset-angles 2 0 30 0\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(2);
  editor.key("i");  // key the selected bone at t = 0
  scrub_to(editor, 0.6);
  double x, y;
  ASSERT_TRUE(editor.centre("pose.slider.1", x, y));
  const nlohmann::json before_pose = editor.state();
  const auto& r = before_pose["ui"]["rects"]["pose.slider.1"];
  editor.click(r[0].get<double>() + 0.75 * (r[2].get<double>() - r[0].get<double>()), y);  // bend towards +75°
  editor.key("i");
  nlohmann::json s = editor.state();
  kinema::Track track = track_of(s, 2);
  ASSERT_EQ(track.keys.size(), 2u) << current_tracks(s).dump();
  EXPECT_EQ(track.keys[0].second[1], 30.0);
  const double t1 = track.keys[1].first, bend1 = track.keys[1].second[1];
  EXPECT_GT(bend1, 50.0);

  // Playback between the keys is the engine's interpolation of them.
  scrub_to(editor, 0.5 * t1);
  s = editor.state();
  const Eigen::Vector3d expected = kinema::sample_track(track, s["time"].get<double>());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s["angles"][2][a].get<double>(), expected[a], 1e-9);

  // Drag the second key a quarter second later (the clip is 1 s): it keeps its value.
  const double row = s["ui"]["rows"]["2"];
  editor.drag(ruler_x(s, t1), row, ruler_x(s, t1 + 0.25), row);
  s = editor.state();
  track = track_of(s, 2);
  ASSERT_EQ(track.keys.size(), 2u);
  EXPECT_NEAR(track.keys[1].first, t1 + 0.25, 1.0 / 30 + 1e-9);
  EXPECT_EQ(track.keys[1].second[1], bend1);
  const double t2 = track.keys[1].first;
  scrub_to(editor, t2);
  s = editor.state();
  EXPECT_NEAR(s["angles"][2][1].get<double>(), kinema::sample_track(track, s["time"].get<double>())[1], 1e-9);

  // Delete the (still selected) moved key: playback holds the first key's pose.
  const nlohmann::json before_delete = s["document"];
  editor.key("Delete");
  s = editor.state();
  ASSERT_EQ(track_of(s, 2).keys.size(), 1u);
  EXPECT_EQ(s["angles"][2][1], 30.0);

  // Undo brings back exactly the document before the delete.
  editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["document"], before_delete);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(EditorWindow, SavingWithCtrlSAndReopeningGivesTheSameDocument) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("editor_save");
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "set-angles 3 0 12.345678901234567 0\nadd-target 6\npin-target 0 on\n"
                           "scrub 1.5\nkey-all\ninterpolation 4 step\nset-limits 5 0 -33.3 0 0 44.4 0\nwait-frames 1\n";
  nlohmann::json saved;
  const std::string path = dir + "/arm.kinema";
  {
    START_EDITOR(editor, rig, dir, {"--script", script});
    editor.wait_frames(2);
    editor.key("ctrl+s");
    editor.type(path);
    editor.key("Return");
    const nlohmann::json s = editor.state();
    EXPECT_FALSE(s["dirty"].get<bool>()) << s["messages"].dump();
    EXPECT_EQ(s["path"], path);
    saved = s["document"];
    EXPECT_EQ(editor.quit(), 0) << editor.log();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  START_EDITOR(reopened, path, dir);
  EXPECT_EQ(reopened.state()["document"], saved);
  EXPECT_EQ(reopened.quit(), 0) << reopened.log();
  EXPECT_EQ(reopened.state()["validation_messages"], 0) << reopened.log();
}

// The real editor on a rig with morph targets (gltf_morph_rigs.h's
// morph_chain_rig: mesh "face", targets "smile" and "blink"; its clip's
// weights channel gives blink 0 at 0 s): a blink weight moves the drawn mesh
// (screenshots before and after `set-morph`, undone), then a real mouse drag
// on the Morphs panel's blink slider changes the weight shown and the
// document in one undo step, the key button keys it at the playhead, a second
// drag poses it over its key, and Ctrl+Z undoes each step back to the opened
// document.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>

#include "editor_harness.h"
#include "screenshot_pixels.h"
#include "engine/gltf_morph_rigs.h"

using kinema_test::Editor;

TEST(EditorWindow, AMorphSliderDraggedWithTheMouseSetsTheWeightAndKeysAndUndoes) {
  const std::string dir = kinema_test::scratch_dir("editor_morphs");
  const std::string rig = dir + "/face.gltf";
  gltf_test::morph_chain_rig().write_gltf(rig);
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "display bones off\nframe-all\nwait-frames 2\nscreenshot " << dir << "/before.png\n"
                        << "wait-frames 2\nset-morph face blink 1\nwait-frames 2\nscreenshot " << dir
                        << "/after.png\nwait-frames 2\nundo\nwait-frames 1\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(14);
  const nlohmann::json opened = editor.state();
  ASSERT_TRUE(opened["messages"].empty()) << opened["messages"].dump();
  EXPECT_EQ(opened["undo_depth"], 0);
  EXPECT_GT(kinema_test::differing_in_view(dir + "/before.png", dir + "/after.png", opened["view_rect"]), 50)
      << "a blink weight of 1 must move the drawn mesh";
  ASSERT_EQ(opened["morph_weights"], nlohmann::json::parse("[[0.0, 0.0]]")) << opened["morph_weights"].dump();
  ASSERT_TRUE(opened["ui"]["rects"].contains("morph.slider.0.1")) << opened["ui"]["rects"].dump();
  ASSERT_TRUE(opened["ui"]["morph_rows"].contains("0")) << opened["ui"].dump();
  const auto& r = opened["ui"]["rects"]["morph.slider.0.1"];
  const double x0 = r[0], y0 = r[1], x1 = r[2], y1 = r[3], y = 0.5 * (y0 + y1);

  // Drag the blink slider from its left end to three quarters of the way.
  editor.drag(x0 + 2, y, x0 + 0.75 * (x1 - x0), y);
  nlohmann::json s = editor.state();
  const double blink = s["morph_weights"][0][1];
  EXPECT_GT(blink, 0.5) << s["morph_weights"].dump();
  EXPECT_LT(blink, 0.95) << s["morph_weights"].dump();
  EXPECT_EQ(s["morph_weights"][0][0], 0.0);  // smile untouched: still the channel's
  EXPECT_EQ(s["document"]["morphs"][0]["weights"][1], blink);
  EXPECT_EQ(s["document"]["morphs"][0]["posed"][1], true);
  EXPECT_EQ(s["undo_depth"].get<int>(), opened["undo_depth"].get<int>() + 1) << "one drag, one undo step";

  // Key it at the playhead with the key button: a track with that weight, no longer posed.
  double kx = 0, ky = 0;
  ASSERT_TRUE(editor.centre("morph.key.0.1", kx, ky));
  editor.click(kx, ky);
  s = editor.state();
  const auto& tracks = s["document"]["clips"][0]["morph_tracks"];
  ASSERT_EQ(tracks.size(), 1u) << tracks.dump();
  EXPECT_EQ(tracks[0]["target"], 1);
  ASSERT_EQ(tracks[0]["keys"].size(), 1u);
  EXPECT_EQ(tracks[0]["keys"][0]["w"], blink);
  EXPECT_EQ(s["document"]["morphs"][0]["posed"][1], false);
  EXPECT_EQ(s["morph_weights"][0][1], blink);

  // A drag on the keyed target's slider poses it over its keys. The panel read
  // the track before the drag's command replaced it (ASan caught the read of
  // the freed track that this once was).
  editor.drag(x0 + 0.75 * (x1 - x0), y, x0 + 0.25 * (x1 - x0), y);
  s = editor.state();
  EXPECT_LT(s["morph_weights"][0][1].get<double>(), blink) << s["morph_weights"].dump();
  EXPECT_EQ(s["document"]["morphs"][0]["posed"][1], true);
  EXPECT_EQ(s["document"]["clips"][0]["morph_tracks"][0]["keys"][0]["w"], blink) << "the key stays";

  // Undo three times: back to the opened document exactly.
  editor.key("ctrl+z");
  editor.key("ctrl+z");
  editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["morph_weights"], opened["morph_weights"]);
  EXPECT_EQ(s["document"]["morphs"], opened["document"]["morphs"]);
  EXPECT_EQ(s["document"]["clips"], opened["document"]["clips"]);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  s = editor.state();
  EXPECT_EQ(s["validation_messages"], 0) << editor.log();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
}

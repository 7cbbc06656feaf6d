// The curve view's weights under real X input (editor_harness.h), on
// gltf_morph_rigs.h's morph_chain_rig (mesh "face", targets "smile" and
// "blink"): three blink keys, the view switched to the face's weights with
// its radio button, a key's point clicked and dragged up and right (its
// weight rises by the pixels' worth, its time lands on a frame, one undo
// step), a box around the other two selects them, a typed weight sets both,
// and Ctrl+Z undoes each step back to the keys the script made.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "editor_harness.h"
#include "engine/gltf_morph_rigs.h"

using kinema_test::Editor;
using kinema_test::curve_x;
using kinema_test::curve_y;
using kinema_test::curve_seconds_per_pixel;
using kinema_test::curve_values_per_pixel;
using nlohmann::json;

namespace {

const json& axes(const json& s) { return s["ui"]["curves"]; }

// Blink's keys as (time, weight) pairs.
std::vector<std::pair<double, double>> blink_keys(const json& s) {
  std::vector<std::pair<double, double>> keys;
  for (const json& track : s["document"]["clips"][0]["morph_tracks"])
    if (track["target"] == 1)
      for (const json& k : track["keys"]) keys.push_back({k["t"].get<double>(), k["w"].get<double>()});
  return keys;
}

}  // namespace

TEST(EditorMorphCurves, WeightKeysAreDraggedBoxedAndTypedInTheCurveView) {
  const std::string dir = kinema_test::scratch_dir("editor_morph_curves");
  const std::string rig = dir + "/face.gltf";
  gltf_test::morph_chain_rig().write_gltf(rig);
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << "scrub 0\nset-morph face blink 0.2\nkey-morph face blink\n"
                        << "scrub 1\nset-morph face blink 0.8\nkey-morph face blink\n"
                        << "scrub 1.5\nset-morph face blink 0.4\nkey-morph face blink\nwait-frames 2\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(14);
  json s = editor.state();
  ASSERT_EQ(blink_keys(s), (std::vector<std::pair<double, double>>{{0.0, 0.2}, {1.0, 0.8}, {1.5, 0.4}}))
      << s["document"]["clips"].dump();
  const json keyed = s["document"]["clips"];
  const long depth = s["undo_depth"];

  // Show the face's weights instead of the angles.
  double x = 0, y = 0;
  ASSERT_TRUE(editor.centre("curves.source.0", x, y)) << s["ui"]["rects"].dump();
  editor.click(x, y);
  s = editor.state();
  ASSERT_EQ(axes(s)["morph_set"], 0);

  // Click the middle key, then drag it 30 px up and 23 px right.
  x = curve_x(s, 1.0), y = curve_y(s, 0.8);
  editor.click(x, y);
  s = editor.state();
  ASSERT_EQ(axes(s)["morph_selected"].size(), 1u) << axes(s).dump();
  EXPECT_EQ(axes(s)["morph_selected"][0]["time"], 1.0);
  editor.drag(x, y, x + 23, y - 30);
  s = editor.state();
  auto keys = blink_keys(s);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_NEAR(keys[1].second, 0.8 + 30 * curve_values_per_pixel(s), 1e-6);
  EXPECT_NEAR(keys[1].first, 1.0 + 23 * curve_seconds_per_pixel(s), 0.5 / 30 + 1e-9);
  EXPECT_NE(keys[1].first, 1.0);
  EXPECT_NEAR(keys[1].first * 30, std::round(keys[1].first * 30), 1e-6) << "lands on a frame";
  EXPECT_EQ(keys[0], (std::pair<double, double>{0.0, 0.2}));
  EXPECT_EQ(keys[2], (std::pair<double, double>{1.5, 0.4}));
  EXPECT_EQ(s["undo_depth"].get<long>(), depth + 1) << "one drag, one undo step";

  // A box around the two others (the moved key is above the box) selects them.
  editor.drag(curve_x(s, -0.02), curve_y(s, 0.5), curve_x(s, 1.6), curve_y(s, 0.1));
  s = editor.state();
  ASSERT_EQ(axes(s)["morph_selected"].size(), 2u) << axes(s).dump();

  // A typed weight sets both.
  ASSERT_TRUE(editor.centre("curves.value", x, y));
  editor.click(x, y);
  editor.key("ctrl+a");
  editor.type("0.65");
  editor.key("Return");
  s = editor.state();
  keys = blink_keys(s);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[0].second, 0.65);
  EXPECT_EQ(keys[2].second, 0.65);
  EXPECT_EQ(s["undo_depth"].get<long>(), depth + 2);

  // Undo both steps: the keys the script made.
  editor.click(curve_x(s, 0.5), curve_y(s, 1.5));  // the plot has the focus, not the field
  editor.key("ctrl+z");
  editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["document"]["clips"], keyed);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  s = editor.state();
  EXPECT_EQ(s["validation_messages"], 0) << editor.log();
  EXPECT_TRUE(s["messages"].empty()) << s["messages"].dump();
}

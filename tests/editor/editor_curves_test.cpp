// The curve view under real X input (editor_harness.h): points are aimed at
// through the axes the state dump reports (ui.curves), and every edit is read
// back from the document in the dump. On a file's motion (a BVH written
// here, and the Fox's glTF) the curves show that motion, and a dragged point
// edits it there.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "editor_harness.h"
#include "engine/bvh_walk.h"
#include "kinema/document/bake_clip.h"
#include "kinema/offline/load_model.h"

using kinema_test::Editor;
using kinema_test::curve_x;
using kinema_test::curve_y;
using kinema_test::curve_seconds_per_pixel;
using kinema_test::curve_values_per_pixel;
using nlohmann::json;

namespace {

// The lamp's bend joint (bone 2, bend limits [-60, 120] degrees, twists locked
// at 0) keyed at 0, 0.5 and 0.8 s with bends 30, 60 and 40.
const char* const kSetup =
    "select 2\nset-angles 2 0 30 0\nkey-selected\nscrub 0.5\nset-angles 2 0 60 0\nkey-selected\n"
    "scrub 0.8\nset-angles 2 0 40 0\nkey-selected\nwait-frames 2\n";

std::vector<std::string> setup_args(const std::string& dir) {
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << kSetup;
  return {"--script", script};
}

const json& axes(const json& s) { return s["ui"]["curves"]; }

// Bone 2's keys as (time, bend) pairs.
std::vector<std::pair<double, double>> bends(const json& s) {
  std::vector<std::pair<double, double>> keys;
  for (const json& track : s["document"]["clips"][s["document"]["clip"].get<int>()]["tracks"])
    if (track["bone"] == 2)
      for (const json& k : track["keys"]) keys.push_back({k["t"].get<double>(), k["xzx"][1].get<double>()});
  return keys;
}

// The selected curve points as (time, channel) pairs.
std::vector<std::pair<double, int>> selected(const json& s) {
  std::vector<std::pair<double, int>> points;
  for (const json& p : axes(s)["selected"]) points.push_back({p["time"].get<double>(), p["channel"].get<int>()});
  return points;
}

void show_bend_only(const Editor& editor) {
  double x, y;
  ASSERT_TRUE(editor.centre("curves.channel.1", x, y));
  editor.click(x, y);
  ASSERT_EQ(axes(editor.state())["channel"], 1);
}

bool on_a_frame(double t) { return std::abs(t * 30 - std::round(t * 30)) < 1e-6; }

}  // namespace

TEST(EditorCurves, DraggingAKeyChangesItsValueAndRetimesItToAFrameInOneUndoStep) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_drag");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  ASSERT_EQ(bends(s).size(), 3u) << s["document"].dump();
  const json tracks_before = s["document"]["clips"];
  const long depth_before = s["undo_depth"];

  // Clicking the middle key's bend selects that one point (and its key for the dope sheet).
  const double x = curve_x(s, 0.5), y = curve_y(s, 60);
  editor.click(x, y);
  s = editor.state();
  ASSERT_EQ(selected(s), (std::vector<std::pair<double, int>>{{0.5, 1}}));
  ASSERT_EQ(s["selected_keys"].size(), 1u);
  EXPECT_EQ(s["selected_keys"][0]["time"], 0.5);

  // 40 px up and 37 px right (2.6 frames): the bend rises by 40 px of angle, the key lands on a frame.
  editor.drag(x, y, x + 37, y - 40);
  s = editor.state();
  const auto keys = bends(s);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_NEAR(keys[1].second, 60 + 40 * curve_values_per_pixel(s), 1e-6);
  EXPECT_TRUE(on_a_frame(keys[1].first)) << keys[1].first;
  EXPECT_NEAR(keys[1].first, 0.5 + 37 * curve_seconds_per_pixel(s), 0.5 / 30 + 1e-9);
  EXPECT_NE(keys[1].first, 0.5);
  EXPECT_EQ(keys[0], (std::pair<double, double>{0.0, 30.0}));
  EXPECT_EQ(keys[2], (std::pair<double, double>{0.8, 40.0}));
  for (const json& track : s["document"]["clips"][0]["tracks"])  // the locked twists did not move
    for (const json& k : track["keys"]) EXPECT_EQ(k["xzx"][0], 0.0);
  // The selection followed the key.
  ASSERT_EQ(selected(s).size(), 1u);
  EXPECT_EQ(selected(s)[0].first, keys[1].first);

  // The whole drag is one undo step.
  EXPECT_EQ(s["undo_depth"].get<long>(), depth_before + 1);
  editor.key("ctrl+z");
  s = editor.state();
  EXPECT_EQ(s["document"]["clips"], tracks_before);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(EditorCurves, CtrlDragRetimesFreelyBetweenFrames) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_ctrl");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  const double x = curve_x(s, 0.5), y = curve_y(s, 60);
  editor.click(x, y);
  editor.xdotool("keydown ctrl");
  editor.drag(x, y, x + 37, y);
  editor.xdotool("keyup ctrl");
  editor.wait_frames(2);
  s = editor.state();
  const auto keys = bends(s);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_NEAR(keys[1].first, 0.5 + 37 * curve_seconds_per_pixel(s), 1e-6);
  EXPECT_FALSE(on_a_frame(keys[1].first)) << keys[1].first;
  EXPECT_EQ(keys[1].second, 60.0);  // no vertical motion: the value stays exact
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorCurves, DraggingPastAJointLimitStopsTheValueAtTheLimit) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_limit");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  const double x = curve_x(s, 0.5), y = curve_y(s, 60);
  ASSERT_GT(y - 400, 0);
  ASSERT_GT(60 + 400 * curve_values_per_pixel(s), 120);  // the mouse goes well past the bend's maximum
  editor.click(x, y);
  editor.drag(x, y, x, y - 400, 10);
  s = editor.state();
  EXPECT_EQ(bends(s).at(1), (std::pair<double, double>{0.5, 120.0}));
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorCurves, BoxSelectionReplacesAndShiftClickAddsOrRemovesPoints) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_select");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  // All three angles shown: a box over the first two bends takes those two points only.
  const json& plot = axes(s)["plot"];
  editor.drag(plot[0].get<double>() + 2, plot[1].get<double>() + 2, curve_x(s, 0.6), curve_y(s, 20));
  s = editor.state();
  EXPECT_EQ(selected(s), (std::vector<std::pair<double, int>>{{0.0, 1}, {0.5, 1}}));
  EXPECT_EQ(s["selected_keys"].size(), 2u);

  // Shift+click adds the last bend; Shift+click on the first takes it away again.
  editor.xdotool("keydown shift");
  editor.click(curve_x(s, 0.8), curve_y(s, 40));
  s = editor.state();
  EXPECT_EQ(selected(s), (std::vector<std::pair<double, int>>{{0.0, 1}, {0.5, 1}, {0.8, 1}}));
  editor.click(curve_x(s, 0.0), curve_y(s, 30));
  editor.xdotool("keyup shift");
  editor.wait_frames(2);
  s = editor.state();
  EXPECT_EQ(selected(s), (std::vector<std::pair<double, int>>{{0.5, 1}, {0.8, 1}}));
  EXPECT_EQ(s["selected_keys"].size(), 2u);

  // A Shift box adds; a plain click on empty space clears.
  ASSERT_NO_FATAL_FAILURE(show_bend_only(editor));
  s = editor.state();
  editor.xdotool("keydown shift");
  editor.drag(curve_x(s, -0.02), curve_y(s, 35), curve_x(s, 0.1), curve_y(s, 25));
  editor.xdotool("keyup shift");
  editor.wait_frames(2);
  s = editor.state();
  EXPECT_EQ(selected(s).size(), 3u);
  editor.click(curve_x(s, 0.3), curve_y(s, 58));
  s = editor.state();
  EXPECT_TRUE(selected(s).empty());
  EXPECT_TRUE(s["selected_keys"].empty());
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorCurves, ATypedValueSetsTheSelectedKeyAndIsClampedToTheLimit) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_typed");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  editor.click(curve_x(s, 0.5), curve_y(s, 60));
  double x, y;
  ASSERT_TRUE(editor.centre("curves.value", x, y));
  auto type_value = [&](const std::string& text) {
    editor.click(x, y);
    editor.key("ctrl+a");
    editor.type(text);
    editor.key("Return");
  };
  type_value("47.25");
  s = editor.state();
  EXPECT_EQ(bends(s).at(1), (std::pair<double, double>{0.5, 47.25}));
  type_value("200");
  s = editor.state();
  EXPECT_EQ(bends(s).at(1), (std::pair<double, double>{0.5, 120.0}));
  EXPECT_EQ(bends(s).at(0).second, 30.0);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorCurves, WheelZoomsEachAxisMiddleDragPansAndHomeFramesTheCurvesNotTheView) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_view");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  const json framed = axes(editor.state());
  auto span = [](const json& c, const char* a, const char* b) { return c[b].get<double>() - c[a].get<double>(); };
  double x, y;
  ASSERT_TRUE(editor.centre("curves.plot", x, y));
  editor.move(x, y);
  editor.xdotool("click 4");  // wheel up: zoom in on time
  editor.wait_frames(3);
  json c = axes(editor.state());
  EXPECT_LT(span(c, "t0", "t1"), span(framed, "t0", "t1"));
  EXPECT_EQ(span(c, "v0", "v1"), span(framed, "v0", "v1"));
  editor.xdotool("keydown ctrl");
  editor.wait_frames(2);
  editor.xdotool("click 4");  // Ctrl+wheel: zoom in on the angles
  editor.wait_frames(3);
  editor.xdotool("keyup ctrl");
  editor.wait_frames(2);
  const json zoomed = axes(editor.state());
  EXPECT_LT(span(zoomed, "v0", "v1"), span(framed, "v0", "v1"));
  EXPECT_EQ(span(zoomed, "t0", "t1"), span(c, "t0", "t1"));

  // Middle-drag 50 px left and 20 px up: the curves follow the hand, so later
  // times and lower angles come into view.
  editor.press(2);
  editor.wait_frames(2);
  for (int i = 1; i <= 5; ++i) editor.move(x - 10 * i, y - 4 * i);
  editor.release(2);
  editor.wait_frames(2);
  c = axes(editor.state());
  EXPECT_NEAR(c["t0"].get<double>() - zoomed["t0"].get<double>(), 50 * curve_seconds_per_pixel(editor.state()), 1e-9);
  EXPECT_NEAR(c["v0"].get<double>() - zoomed["v0"].get<double>(), -20 * curve_values_per_pixel(editor.state()), 1e-9);

  // Zoom the 3D view, then Home over the curves: the curves are framed again, the camera stays.
  editor.key("KP_Add");
  const json camera = editor.state()["document"]["camera"];
  editor.move(x, y);
  editor.key("Home");
  const json s = editor.state();
  EXPECT_EQ(axes(s)["t0"], framed["t0"]);
  EXPECT_EQ(axes(s)["t1"], framed["t1"]);
  EXPECT_EQ(axes(s)["v0"], framed["v0"]);
  EXPECT_EQ(axes(s)["v1"], framed["v1"]);
  EXPECT_EQ(s["document"]["camera"], camera);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

TEST(EditorCurves, ADopeSheetDragCarriesTheCurveSelectionWithItsKey) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const std::string dir = kinema_test::scratch_dir("editor_curves_dope_drag");
  START_EDITOR(editor, rig, dir, setup_args(dir));
  editor.wait_frames(2);
  json s = editor.state();
  // The middle key's bend alone, selected in the curves.
  editor.click(curve_x(s, 0.5), curve_y(s, 60));
  ASSERT_EQ(selected(editor.state()), (std::vector<std::pair<double, int>>{{0.5, 1}}));

  // The same key dragged along its dope sheet row: the curve selection stays that one angle, at the new time.
  s = editor.state();
  const double y = s["ui"]["rows"]["2"];
  editor.drag(kinema_test::ruler_x(s, 0.5), y, kinema_test::ruler_x(s, 0.6), y);
  s = editor.state();
  const auto keys = bends(s);
  ASSERT_EQ(keys.size(), 3u);
  ASSERT_NE(keys[1].first, 0.5) << "the key did not move";
  EXPECT_EQ(selected(s), (std::vector<std::pair<double, int>>{{keys[1].first, 1}}));
  EXPECT_EQ(editor.quit(), 0) << editor.log();
}

// Opens `rig`, bakes its first clip, shows `bone_name`'s bend and drags the
// bend of that bone's key `key` 40 px up with real input: the curves show the
// file's motion (not the baked keys' zeros), the key shows where it was
// dragged, no other key changes, the pose at the key moves, and undo gives the
// clip back.
void drag_a_key_of_a_files_motion(const std::string& rig, const std::string& dir, const std::string& bone_name, int key) {
  kinema::Document doc = kinema::make_document(std::make_shared<const kinema::Model>(kinema::load_model(rig)));
  int bone = -1;
  for (std::size_t b = 0; b < doc.state.skeleton.size(); ++b)
    if (doc.state.skeleton[b].name == bone_name) bone = static_cast<int>(b);
  ASSERT_GE(bone, 0) << bone_name;
  doc.state.clip().tracks = kinema::bake_clip(doc, 0);
  const kinema::Track* track = kinema::find_track(doc.state, bone);
  ASSERT_TRUE(track && static_cast<int>(track->keys.size()) > key + 1) << bone_name;
  const double key_time = track->keys[key].first;
  const std::string script = dir + "/setup.txt";
  std::ofstream(script) << std::setprecision(17) << "bake\nselect " << bone << "\nscrub " << key_time
                        << "\nwait-frames 2\n";
  START_EDITOR(editor, rig, dir, {"--script", script});
  editor.wait_frames(3);
  ASSERT_NO_FATAL_FAILURE(show_bend_only(editor));
  json s = editor.state();
  ASSERT_TRUE(s["messages"].empty()) << s["messages"].dump();
  const json clips_before = s["document"]["clips"];
  const long depth_before = s["undo_depth"];

  const json& drawn = axes(s)["keys"];
  ASSERT_EQ(drawn.size(), track->keys.size()) << drawn.dump();
  double lo = 1e9, hi = -1e9, bend = 0;
  for (const json& k : drawn) {
    lo = std::min(lo, k["shown"][1].get<double>());
    hi = std::max(hi, k["shown"][1].get<double>());
    if (k["time"] == key_time) bend = k["shown"][1];
  }
  EXPECT_GT(hi - lo, 2.0) << "the bend curve is the file's motion, not the baked keys' zeros: " << drawn.dump();

  const double x = curve_x(s, key_time), y = curve_y(s, bend);
  const json tips_before = s["tips"];
  editor.click(x, y);
  editor.drag(x, y, x, y - 40);
  s = editor.state();
  const double dv = 40 * curve_values_per_pixel(s);
  int moved_keys = 0;
  for (const json& k : axes(s)["keys"]) {
    if (k["time"] != key_time) continue;
    EXPECT_NEAR(k["shown"][1].get<double>(), bend + dv, 1e-6) << "the key shows where it was dragged";
    ++moved_keys;
  }
  EXPECT_EQ(moved_keys, 1);
  const json& tracks = s["document"]["clips"][0]["tracks"];
  const json& tracks_before = clips_before[0]["tracks"];
  ASSERT_EQ(tracks.size(), tracks_before.size());
  for (std::size_t i = 0; i < tracks.size(); ++i)
    for (std::size_t k = 0; k < tracks[i]["keys"].size(); ++k) {
      const bool dragged = tracks[i]["bone"] == bone && tracks[i]["keys"][k]["t"] == key_time;
      if (!dragged) {
        EXPECT_EQ(tracks[i]["keys"][k], tracks_before[i]["keys"][k]) << "bone " << tracks[i]["bone"];
      }
    }
  double size = 0, tip_moved = 0;
  for (std::size_t b = 0; b < s["tips"].size(); ++b)
    for (int c = 0; c < 3; ++c) {
      size = std::max(size, std::abs(tips_before[b][c].get<double>()));
      tip_moved = std::max(tip_moved, std::abs(s["tips"][b][c].get<double>() - tips_before[b][c].get<double>()));
    }
  EXPECT_GT(tip_moved, 1e-3 * size) << "the pose at the key changed";
  EXPECT_EQ(s["undo_depth"].get<long>(), depth_before + 1) << "one drag, one undo step";
  editor.key("ctrl+z");
  EXPECT_EQ(editor.state()["document"]["clips"], clips_before);
  EXPECT_EQ(editor.quit(), 0) << editor.log();
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

TEST(EditorCurves, ABvhFilesMotionShowsInTheCurvesAndADraggedKeyMovesThePoseThere) {
  const std::string dir = kinema_test::scratch_dir("editor_curves_bvh");
  const std::string rig = dir + "/walk.bvh";
  std::ofstream(rig) << bvh_walk::bvh_text();
  drag_a_key_of_a_files_motion(rig, dir, "LeftLeg", 2);
}

TEST(EditorCurves, AGltfFilesMotionShowsInTheCurvesAndADraggedKeyMovesThePoseThere) {
  REQUIRE_SHARED_ASSET(rig, "gltf/Fox/Fox.glb");
  drag_a_key_of_a_files_motion(rig, kinema_test::scratch_dir("editor_curves_gltf"), "b_LeftLeg01_015", 3);
}

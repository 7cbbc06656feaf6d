// The timeline's habits without a window: preview range and marker commands
// (undone exactly, bad arguments rejected), key jumps, the playback range's
// ends, autokey on every kind of pose edit as one undo step, and the script
// verbs that drive them.
#include <gtest/gtest.h>

#include "kinema/document/commands.h"
#include "editor/script/script.h"
#include "editor/session/session.h"
#include "editor_test_rig.h"
#include "kinema/runtime/error.h"

using namespace kinema;
using namespace kinema::editor;

namespace {

Document chain_document() {
  Document doc = make_document(kinema_test::chain_rig());
  doc.state.clip().length = 2.0;
  return doc;
}

// Applying `command` to `state` is rejected and changes nothing.
void expect_rejected(DocumentState& state, const Command& command) {
  History h;
  const DocumentState before = state;
  EXPECT_THROW(h.execute(state, command), Error) << command.label;
  EXPECT_EQ(state, before);
}

void run_script(Session& s, const std::string& text) {
  ScriptRunner runner(parse_script(text, "test.txt"), "test.txt");
  for (int frame = 0; frame < 10; ++frame) runner.frame(s, {});
}

}  // namespace

TEST(PreviewRange, IsSetChangedAndClearedAsUndoSteps) {
  Document doc = chain_document();
  const DocumentState start = doc.state;
  History h;
  h.execute(doc.state, set_preview_range(0.5, 1.5));
  EXPECT_TRUE(doc.state.clip().preview.on);
  EXPECT_EQ(doc.state.clip().preview.start, 0.5);
  EXPECT_EQ(doc.state.clip().preview.end, 1.5);
  const DocumentState set = doc.state;
  h.execute(doc.state, clear_preview_range());
  EXPECT_FALSE(doc.state.clip().preview.on);
  h.undo(doc.state);
  EXPECT_EQ(doc.state, set);
  h.undo(doc.state);
  EXPECT_EQ(doc.state, start);
}

TEST(PreviewRange, ADragIsOneUndoStep) {
  Document doc = chain_document();
  History h;
  for (double end = 0.6; end < 1.5; end += 0.1) h.execute(doc.state, set_preview_range(0.5, end, "preview-drag"));
  h.end_gesture();
  EXPECT_EQ(h.undo_depth(), 1u);
  h.undo(doc.state);
  EXPECT_FALSE(doc.state.clip().preview.on);
}

TEST(PreviewRange, RejectsRangesOutsideTheClipOrEndingBeforeTheyStart) {
  Document doc = chain_document();
  expect_rejected(doc.state, set_preview_range(-0.1, 1.0));
  expect_rejected(doc.state, set_preview_range(0.5, 2.5));
  expect_rejected(doc.state, set_preview_range(1.0, 1.0));
  expect_rejected(doc.state, set_preview_range(1.5, 0.5));
  expect_rejected(doc.state, set_preview_range(0.5, std::nan("")));
}

TEST(PreviewRange, BelongsToItsClip) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, set_preview_range(0.5, 1.5));
  h.execute(doc.state, add_clip("jump", 1.0));
  EXPECT_FALSE(doc.state.clip().preview.on);
  h.execute(doc.state, kinema::choose_clip(0));
  EXPECT_TRUE(doc.state.clip().preview.on);
}

TEST(PreviewRange, ClipLengthCannotCutOffTheRangeOrAMarker) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, set_preview_range(0.5, 1.5));
  expect_rejected(doc.state, set_clip_length(1.25));
  h.execute(doc.state, clear_preview_range());
  h.execute(doc.state, add_marker("land", 1.75));
  expect_rejected(doc.state, set_clip_length(1.5));
  h.execute(doc.state, set_clip_length(1.75));
  EXPECT_EQ(doc.state.clip().length, 1.75);
}

TEST(Markers, AreAddedRenamedMovedAndDeletedAsUndoSteps) {
  Document doc = chain_document();
  History h;
  std::vector<DocumentState> states = {doc.state};
  h.execute(doc.state, add_marker("contact", 0.2));
  states.push_back(doc.state);
  h.execute(doc.state, add_marker("passing", 0.6));
  states.push_back(doc.state);
  h.execute(doc.state, rename_marker(0, "heel strike"));
  states.push_back(doc.state);
  h.execute(doc.state, move_marker(1, 0.9));
  states.push_back(doc.state);
  h.execute(doc.state, delete_marker(0));
  ASSERT_EQ(doc.state.clip().markers.size(), 1u);
  EXPECT_EQ(doc.state.clip().markers[0].name, "passing");
  EXPECT_EQ(doc.state.clip().markers[0].time, 0.9);
  for (int k = static_cast<int>(states.size()) - 1; k >= 0; --k) {
    h.undo(doc.state);
    EXPECT_EQ(doc.state, states[k]) << "undo to step " << k;
  }
}

TEST(Markers, ADragIsOneUndoStep) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, add_marker("contact", 0.2));
  h.end_gesture();
  for (double t = 0.3; t < 1.0; t += 0.1) h.execute(doc.state, move_marker(0, t, "marker-drag"));
  h.end_gesture();
  EXPECT_EQ(h.undo_depth(), 2u);
  h.undo(doc.state);
  EXPECT_EQ(doc.state.clip().markers[0].time, 0.2);
}

TEST(Markers, RejectEmptyOrTakenNamesTimesOutsideTheClipAndMissingMarkers) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, add_marker("contact", 0.2));
  h.execute(doc.state, add_marker("passing", 0.6));
  expect_rejected(doc.state, add_marker("", 0.5));
  expect_rejected(doc.state, add_marker("contact", 0.5));
  expect_rejected(doc.state, add_marker("late", 2.5));
  expect_rejected(doc.state, rename_marker(1, "contact"));
  expect_rejected(doc.state, rename_marker(0, ""));
  expect_rejected(doc.state, move_marker(0, -1.0));
  expect_rejected(doc.state, move_marker(2, 0.5));
  expect_rejected(doc.state, delete_marker(-1));
}

TEST(KeyJumps, GoToTheSelectedBonesNextAndPreviousKeys) {
  Session s(chain_document());
  s.execute(insert_keys({0}, {Eigen::Vector3d::Zero()}, 0.5));
  s.execute(insert_keys({0}, {Eigen::Vector3d::Zero()}, 1.5));
  s.execute(insert_keys({1}, {Eigen::Vector3d::Zero()}, 1.0));
  s.doc.selected_bone = 0;
  s.scrub(0.0);
  EXPECT_TRUE(s.jump_to_key(1));
  EXPECT_EQ(s.doc.time, 0.5);
  EXPECT_TRUE(s.jump_to_key(1));
  EXPECT_EQ(s.doc.time, 1.5);  // bone 1's key at 1.0 is not the selected bone's
  EXPECT_FALSE(s.jump_to_key(1));
  EXPECT_EQ(s.doc.time, 1.5);
  EXPECT_TRUE(s.jump_to_key(-1));
  EXPECT_EQ(s.doc.time, 0.5);
  EXPECT_FALSE(s.jump_to_key(-1));
}

TEST(KeyJumps, GoToEveryTracksKeysWhenTheSelectedBoneHasNone) {
  Session s(chain_document());
  s.execute(insert_keys({0}, {Eigen::Vector3d::Zero()}, 0.5));
  s.execute(insert_keys({1}, {Eigen::Vector3d::Zero()}, 1.0));
  s.doc.selected_bone = 2;
  s.scrub(0.7);
  EXPECT_TRUE(s.jump_to_key(1));
  EXPECT_EQ(s.doc.time, 1.0);
  EXPECT_TRUE(s.jump_to_key(-1));
  EXPECT_EQ(s.doc.time, 0.5);
  s.doc.selected_bone = -1;
  EXPECT_TRUE(s.jump_to_key(1));
  EXPECT_EQ(s.doc.time, 1.0);
}

TEST(PlaybackRange, JumpsAndPlayStartAtThePreviewRangesEnds) {
  Session s(chain_document());
  s.jump_to_end();
  EXPECT_EQ(s.doc.time, 2.0);
  s.execute(set_preview_range(0.5, 1.5));
  s.jump_to_start();
  EXPECT_EQ(s.doc.time, 0.5);
  s.jump_to_end();
  EXPECT_EQ(s.doc.time, 1.5);
  // Play from outside the range starts at its start, and stays inside it.
  s.scrub(1.9);
  s.toggle_play();
  EXPECT_EQ(s.doc.time, 0.5);
  for (int frame = 0; frame < 100; ++frame) {
    s.animate(1.0 / 30);
    EXPECT_GE(s.doc.time, 0.5);
    EXPECT_LE(s.doc.time, 1.5);
  }
}

TEST(Autokey, KeysAPoseEditAtThePlayheadInTheSameUndoStep) {
  Session s(chain_document());
  s.doc.autokey = true;
  s.scrub(0.5);
  ASSERT_TRUE(s.edit_pose(set_angles(1, Eigen::Vector3d(0, 30, 0)), {1}));
  const Track* track = find_track(s.doc.state, 1);
  ASSERT_NE(track, nullptr);
  ASSERT_EQ(track->keys.size(), 1u);
  EXPECT_EQ(track->keys[0].first, 0.5);
  EXPECT_EQ(track->keys[0].second, Eigen::Vector3d(0, 30, 0));
  EXPECT_EQ(s.shown[1].xzx, Eigen::Vector3d(0, 30, 0));
  EXPECT_EQ(s.history.undo_depth(), 1u);
  s.undo();
  EXPECT_EQ(find_track(s.doc.state, 1), nullptr);
  EXPECT_EQ(s.shown[1].xzx, Eigen::Vector3d::Zero());
}

TEST(Autokey, ASliderDragIsOneUndoStepKeyedAtItsLastValue) {
  Session s(chain_document());
  s.doc.autokey = true;
  s.scrub(1.0);
  for (double bend = 1; bend <= 40; bend += 3) s.edit_pose(set_angles(0, Eigen::Vector3d(0, bend, 0)), {0});
  s.history.end_gesture();
  EXPECT_EQ(s.history.undo_depth(), 1u);
  const Track* track = find_track(s.doc.state, 0);
  ASSERT_NE(track, nullptr);
  ASSERT_EQ(track->keys.size(), 1u);
  EXPECT_EQ(track->keys[0].second[1], 40.0);
}

TEST(Autokey, KeysTheClampedAnglesTheEditGave) {
  Session s(chain_document());
  s.execute(set_limits(2, Eigen::Vector3d(-10, -20, -10), Eigen::Vector3d(10, 20, 10)));
  s.doc.autokey = true;
  s.edit_pose(set_angles(2, Eigen::Vector3d(0, 90, 0)), {2});
  EXPECT_EQ(find_track(s.doc.state, 2)->keys[0].second, Eigen::Vector3d(0, 20, 0));
}

TEST(Autokey, OffAPoseEditKeysNothing) {
  Session s(chain_document());
  s.edit_pose(set_angles(1, Eigen::Vector3d(0, 30, 0)), {1});
  EXPECT_EQ(find_track(s.doc.state, 1), nullptr);
}

TEST(Autokey, KeysPastedPosesAndResets) {
  Session s(chain_document());
  s.execute(set_angles(0, Eigen::Vector3d(0, 25, 0)));
  s.execute(set_angles(1, Eigen::Vector3d(0, -15, 0)));
  s.doc.selected_bone = -1;
  s.copy_pose();
  s.execute(reset_pose());
  s.doc.autokey = true;
  s.scrub(0.4);
  const std::size_t depth = s.history.undo_depth();
  s.paste_pose();
  EXPECT_EQ(s.history.undo_depth(), depth + 1);
  for (int b = 0; b < 3; ++b) ASSERT_NE(find_track(s.doc.state, b), nullptr) << b;
  EXPECT_EQ(find_track(s.doc.state, 1)->keys[0].second[1], -15.0);
  s.scrub(1.2);
  s.edit_pose(reset_pose(), s.every_bone());
  EXPECT_EQ(find_track(s.doc.state, 0)->keys.size(), 2u);
  EXPECT_EQ(find_track(s.doc.state, 0)->keys[1].second, Eigen::Vector3d::Zero());
}

TEST(Autokey, KeysTheBonesAnIkDragMovedAsOneUndoStep) {
  Session s(chain_document());
  s.add_target_at_tip(2);
  s.doc.autokey = true;
  s.scrub(0.8);
  const std::size_t depth = s.history.undo_depth();
  s.begin_drag(0);
  for (int frame = 1; frame <= 5; ++frame) {
    s.drag_to(Eigen::Vector3d(3.0 - 0.2 * frame, 0.3 * frame, 0));
    s.animate(0);
    s.solve_ik();
    s.forward();
  }
  s.end_drag();
  EXPECT_EQ(s.history.undo_depth(), depth + 1);
  int keyed = 0;
  for (int b = 0; b < 3; ++b)
    if (const Track* track = find_track(s.doc.state, b)) {
      ASSERT_EQ(track->keys.size(), 1u);
      EXPECT_EQ(track->keys[0].first, 0.8);
      EXPECT_EQ(track->keys[0].second, s.shown[b].xzx);
      ++keyed;
    }
  EXPECT_GT(keyed, 0);
  s.undo();
  for (int b = 0; b < 3; ++b) EXPECT_EQ(find_track(s.doc.state, b), nullptr);
}

TEST(TimelineScript, VerbsSetTheRangeJumpToKeysEditMarkersAndToggleAutokey) {
  Session s(chain_document());
  run_script(s,
             "preview-range 0.25 1.75\n"
             "autokey on\n"
             "scrub 0.5\nset-angles 0 0 10 0\n"
             "scrub 1.5\nset-angles 0 0 20 0\n"
             "scrub 0\nnext-key\nadd-marker\nadd-marker contact\n"
             "next-key\nrename-marker contact land\nmove-marker land 1.25\n"
             "prev-key\nadd-marker\ndelete-marker F_15.2\n"
             "autokey off\n");
  EXPECT_TRUE(s.messages.empty()) << s.messages.front();
  const DocumentClip& clip = s.doc.state.clip();
  EXPECT_TRUE(clip.preview.on);
  EXPECT_EQ(clip.preview.start, 0.25);
  EXPECT_EQ(clip.preview.end, 1.75);
  ASSERT_EQ(find_track(s.doc.state, 0)->keys.size(), 2u);
  ASSERT_EQ(clip.markers.size(), 2u);
  EXPECT_EQ(clip.markers[0].name, "F_15");
  EXPECT_EQ(clip.markers[0].time, 0.5);
  EXPECT_EQ(clip.markers[1].name, "land");
  EXPECT_EQ(clip.markers[1].time, 1.25);
  EXPECT_EQ(s.doc.time, 0.5);
  EXPECT_FALSE(s.doc.autokey);
  run_script(s, "clear-preview\n");
  EXPECT_FALSE(s.doc.state.clip().preview.on);
}

TEST(TimelineScript, ANamedMarkerTheClipLacksStopsTheScriptWithItsLine) {
  Session s(chain_document());
  run_script(s, "add-marker contact\nmove-marker heel 0.5\nadd-marker never\n");
  ASSERT_EQ(s.messages.size(), 1u);
  EXPECT_NE(s.messages[0].find("test.txt: line 2"), std::string::npos) << s.messages[0];
  EXPECT_EQ(s.doc.state.clip().markers.size(), 1u);
}

TEST(TimelineScript, ARangeTakesTwoNumbersAndAutokeyOnOrOff) {
  EXPECT_THROW(parse_script("preview-range 0.5 end\n", "test.txt"), Error);
  EXPECT_THROW(parse_script("preview-range 0.5\n", "test.txt"), Error);
  EXPECT_NO_THROW(parse_script("autokey on\nadd-marker\nadd-marker walk\n", "test.txt"));
  Session s(chain_document());
  run_script(s, "autokey 1\n");
  ASSERT_EQ(s.messages.size(), 1u);
  EXPECT_NE(s.messages[0].find("expected on or off"), std::string::npos) << s.messages[0];
  EXPECT_FALSE(s.doc.autokey);
}

// Morph weights and keys without a window: the commands (a slider drag is
// one undo step, keys replace keys at the same time, deleting the last key
// keeps its weight, bad arguments change nothing), undo and redo exact,
// autokey keying in the same step, and the script verbs by name and index.
// The rig is gltf_morph_rigs.h's morph_chain_rig: mesh "face", targets
// "smile" (default 0.25) and "blink" (default 0); its 2 s clip animates both
// with a LINEAR channel: (0, 0) at 0 s, (1, 0.5) at 1 s, (0.2, 1) at 2 s.
#include <gtest/gtest.h>

#include <cmath>

#include "kinema/document/commands.h"
#include "editor/script/script.h"
#include "editor/session/session.h"
#include "engine/gltf_morph_rigs.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace kinema;
using namespace kinema::editor;

namespace {

constexpr int kFace = 0, kSmile = 0, kBlink = 1;

Document morph_document(const std::string& name) {
  const std::string path = kinema_test::scratch_dir("morph_keys_" + name) + "/rig.gltf";
  gltf_test::morph_chain_rig().write_gltf(path);
  return make_document(std::make_shared<const Model>(load_gltf(path)));
}

void run_script(Session& s, const std::string& text) {
  ScriptRunner runner(parse_script(text, "test.txt"), "test.txt");
  for (int frame = 0; frame < 10; ++frame) runner.frame(s, {});
}

void expect_rejected(DocumentState& state, const Command& command) {
  History h;
  const DocumentState before = state;
  EXPECT_THROW(h.execute(state, command), Error) << command.label;
  EXPECT_EQ(state, before);
}

}  // namespace

TEST(MorphKeys, ASliderDragIsOneUndoStepAndUndoRestoresTheWeightsExactly) {
  Session s(morph_document("drag"));
  s.doc.time = 0.5;
  const DocumentState start = s.doc.state;
  for (double w = 0.1; w < 0.95; w += 0.1) s.set_morph(kFace, kBlink, w);
  s.history.end_gesture();
  EXPECT_EQ(s.history.undo_depth(), 1u);
  const DocumentState dragged = s.doc.state;
  EXPECT_EQ(s.doc.state.morph_posed[kFace][kBlink], 1);
  EXPECT_EQ(shown_morph_weights(s.doc)[kFace][kBlink], s.doc.state.morph_weights[kFace][kBlink]);
  s.undo();
  EXPECT_EQ(s.doc.state, start);
  EXPECT_EQ(shown_morph_weights(s.doc)[kFace][kBlink], 0.25);  // the channel: halfway from 0 to 0.5
  s.redo();
  EXPECT_EQ(s.doc.state, dragged);
}

TEST(MorphKeys, DragsOfTwoTargetsAreTwoSteps) {
  Session s(morph_document("two"));
  s.set_morph(kFace, kSmile, 0.3);
  s.set_morph(kFace, kBlink, 0.6);
  EXPECT_EQ(s.history.undo_depth(), 2u);
}

TEST(MorphKeys, KeyingTakesTheShownWeightAndClearsTheOverride) {
  Session s(morph_document("key"));
  s.doc.time = 1.0;
  s.set_morph(kFace, kSmile, 0.75);
  s.history.end_gesture();
  s.key_morph(kFace, kSmile);
  const MorphTrack* track = find_morph_track(s.doc.state, kFace, kSmile);
  ASSERT_NE(track, nullptr);
  ASSERT_EQ(track->keys.size(), 1u);
  EXPECT_EQ(track->keys[0], (WeightKey{1.0, 0.75}));
  EXPECT_EQ(s.doc.state.morph_posed[kFace][kSmile], 0);
  // A lone key holds at every time, over the channel.
  s.doc.time = 0.0;
  EXPECT_EQ(shown_morph_weights(s.doc)[kFace][kSmile], 0.75);
}

TEST(MorphKeys, AKeyedTargetPlaysBackBetweenItsKeys) {
  Session s(morph_document("playback"));
  s.execute(insert_morph_key(kFace, kBlink, 0.0, 0.0));
  s.execute(insert_morph_key(kFace, kBlink, 1.0, 1.0));
  s.execute(insert_morph_key(kFace, kBlink, 0.0, 2.0));
  s.doc.time = 0.5;
  // Catmull-Rom on (0, 0), (1, 1), (2, 0) at 0.5 s: 0.125·1 + 0.5·1 (tangents 1 and 0).
  EXPECT_DOUBLE_EQ(shown_morph_weights(s.doc)[kFace][kBlink], 0.625);
}

TEST(MorphKeys, AKeyAtTheSameTimeReplacesTheOldOne) {
  Document doc = morph_document("replace");
  History h;
  h.execute(doc.state, insert_morph_key(kFace, kSmile, 0.2, 0.5));
  h.execute(doc.state, insert_morph_key(kFace, kSmile, 0.9, 0.5));
  ASSERT_EQ(doc.state.clip().morph_tracks.size(), 1u);
  EXPECT_EQ(doc.state.clip().morph_tracks[0].keys, (std::vector<WeightKey>{{0.5, 0.9}}));
}

TEST(MorphKeys, TracksStaySortedBySetThenTarget) {
  Document doc = morph_document("sorted");
  History h;
  h.execute(doc.state, insert_morph_key(kFace, kBlink, 0.2, 0.5));
  h.execute(doc.state, insert_morph_key(kFace, kSmile, 0.2, 0.5));
  ASSERT_EQ(doc.state.clip().morph_tracks.size(), 2u);
  EXPECT_EQ(doc.state.clip().morph_tracks[0].target, kSmile);
  EXPECT_EQ(doc.state.clip().morph_tracks[1].target, kBlink);
}

TEST(MorphKeys, DeletingTheLastKeyKeepsItsWeightAndDropsTheTrack) {
  Document doc = morph_document("delete");
  History h;
  h.execute(doc.state, insert_morph_key(kFace, kBlink, 0.4, 1.0));
  h.execute(doc.state, set_morph_weight(kFace, kBlink, 0.9));
  h.execute(doc.state, delete_morph_keys({{kFace, kBlink, 1.0}}));
  EXPECT_TRUE(doc.state.clip().morph_tracks.empty());
  EXPECT_EQ(doc.state.morph_weights[kFace][kBlink], 0.4);
  EXPECT_EQ(doc.state.morph_posed[kFace][kBlink], 0);
}

TEST(MorphKeys, BadArgumentsAreRejectedAndChangeNothing) {
  Document doc = morph_document("reject");
  History h;
  h.execute(doc.state, insert_morph_key(kFace, kSmile, 0.5, 1.0));
  expect_rejected(doc.state, set_morph_weight(1, 0, 0.5));
  expect_rejected(doc.state, set_morph_weight(kFace, 2, 0.5));
  expect_rejected(doc.state, set_morph_weight(kFace, -1, 0.5));
  expect_rejected(doc.state, set_morph_weight(kFace, kSmile, NAN));
  expect_rejected(doc.state, insert_morph_key(kFace, kSmile, 0.5, 2.5));
  expect_rejected(doc.state, insert_morph_key(kFace, kSmile, INFINITY, 0.5));
  expect_rejected(doc.state, delete_morph_keys({{kFace, kSmile, 0.5}}));
  expect_rejected(doc.state, delete_morph_keys({{kFace, kBlink, 1.0}}));
  expect_rejected(doc.state, set_clip_length(0.5));  // the morph key at 1 s would fall outside
}

TEST(MorphKeys, AutokeyKeysEverySliderChangeInTheSameUndoStep) {
  Session s(morph_document("autokey"));
  s.doc.autokey = true;
  s.doc.time = 1.5;
  for (double w = 0.1; w < 0.65; w += 0.1) s.set_morph(kFace, kSmile, w);
  s.history.end_gesture();
  EXPECT_EQ(s.history.undo_depth(), 1u);
  const MorphTrack* track = find_morph_track(s.doc.state, kFace, kSmile);
  ASSERT_NE(track, nullptr);
  ASSERT_EQ(track->keys.size(), 1u);
  EXPECT_EQ(track->keys[0].first, 1.5);
  EXPECT_EQ(track->keys[0].second, s.doc.state.morph_weights[kFace][kSmile]);
  EXPECT_EQ(s.doc.state.morph_posed[kFace][kSmile], 0);
  s.undo();
  EXPECT_TRUE(s.doc.state.clip().morph_tracks.empty());
}

TEST(MorphKeys, ChoosingAnotherClipOrRevertingDropsTheOverrides) {
  Session s(morph_document("revert"));
  s.set_morph(kFace, kSmile, 0.9);
  s.execute(revert_to_keys());
  EXPECT_EQ(s.doc.state.morph_posed[kFace][kSmile], 0);
  s.set_morph(kFace, kSmile, 0.9);
  s.execute(add_clip("other", 1.0));
  EXPECT_EQ(s.doc.state.morph_posed[kFace][kSmile], 0);
  // The new clip has no channel: the document's weight shows.
  EXPECT_EQ(shown_morph_weights(s.doc)[kFace][kSmile], 0.9);
}

TEST(MorphKeys, UnkeyDeletesTheKeyAtThePlayheadOnly) {
  Session s(morph_document("unkey"));
  s.doc.time = 0.5;
  s.key_morph(kFace, kBlink);
  s.doc.time = 1.0;
  EXPECT_FALSE(s.unkey_morph(kFace, kBlink));
  EXPECT_EQ(s.messages.size(), 1u);
  s.doc.time = 0.5;
  EXPECT_TRUE(s.unkey_morph(kFace, kBlink));
  EXPECT_TRUE(s.doc.state.clip().morph_tracks.empty());
}

TEST(MorphKeys, ScriptVerbsNameMeshesAndTargetsByNameOrIndex) {
  Session s(morph_document("script"));
  run_script(s, "scrub 1\nset-morph face blink 0.4\nkey-morph 0 1\nscrub 0.5\nset-morph 0 smile 1.5\nkey-morph face smile\n");
  ASSERT_TRUE(s.messages.empty()) << s.messages.front();
  ASSERT_EQ(s.doc.state.clip().morph_tracks.size(), 2u);
  EXPECT_EQ(s.doc.state.clip().morph_tracks[0].keys, (std::vector<WeightKey>{{0.5, 1.5}}));
  EXPECT_EQ(s.doc.state.clip().morph_tracks[1].keys, (std::vector<WeightKey>{{1.0, 0.4}}));
  EXPECT_EQ(s.history.undo_depth(), 4u);
  run_script(s, "unkey-morph face smile\n");
  EXPECT_EQ(s.doc.state.clip().morph_tracks.size(), 1u);
}

TEST(MorphKeys, ScriptVerbsRejectUnknownMeshesTargetsAndWeights) {
  Session s(morph_document("script_bad"));
  run_script(s, "set-morph eyes blink 0.5\n");
  ASSERT_EQ(s.messages.size(), 1u);
  EXPECT_NE(s.messages[0].find("no mesh with morph targets is named or numbered \"eyes\""), std::string::npos)
      << s.messages[0];
  run_script(s, "key-morph face 2\n");
  ASSERT_EQ(s.messages.size(), 2u);
  EXPECT_NE(s.messages[1].find("mesh face has no target named or numbered \"2\""), std::string::npos) << s.messages[1];
  EXPECT_THROW(parse_script("set-morph face blink\n", "test.txt"), Error);
  EXPECT_THROW(parse_script("set-morph face blink half\n", "test.txt"), Error);
  EXPECT_EQ(s.history.undo_depth(), 0u);
}

TEST(MorphKeys, EditingKeysMovesAndReweightsThemTogetherAndRefusesACollision) {
  Document doc = morph_document("edit");
  History h;
  h.execute(doc.state, insert_morph_key(kFace, kBlink, 0.2, 0.0));
  h.execute(doc.state, insert_morph_key(kFace, kBlink, 0.8, 0.5));
  h.execute(doc.state, insert_morph_key(kFace, kBlink, 0.4, 1.0));
  const DocumentState keyed = doc.state;
  // The middle key to 0.7 s at weight 1.1 (more than 1 is allowed, as glTF allows it).
  h.execute(doc.state, edit_morph_keys({{{kFace, kBlink, 0.5}, 0.7, 1.1}}, "Drag", "morph-curve-drag"));
  const MorphTrack* track = find_morph_track(doc.state, kFace, kBlink);
  ASSERT_NE(track, nullptr);
  EXPECT_EQ(track->keys, (std::vector<WeightKey>{{0.0, 0.2}, {0.7, 1.1}, {1.0, 0.4}}));
  // A drag's frames merge: the next one replaces it, from the keys as they were.
  h.execute(doc.state, edit_morph_keys({{{kFace, kBlink, 0.5}, 0.25, 0.9}}, "Drag", "morph-curve-drag"));
  EXPECT_EQ(find_morph_track(doc.state, kFace, kBlink)->keys, (std::vector<WeightKey>{{0.0, 0.2}, {0.25, 0.9}, {1.0, 0.4}}));
  h.end_gesture();
  // Past the next key the order follows the times.
  h.execute(doc.state, edit_morph_keys({{{kFace, kBlink, 0.25}, 1.5, 0.9}}, "Retime"));
  EXPECT_EQ(find_morph_track(doc.state, kFace, kBlink)->keys, (std::vector<WeightKey>{{0.0, 0.2}, {1.0, 0.4}, {1.5, 0.9}}));
  h.undo(doc.state);
  h.undo(doc.state);
  EXPECT_EQ(doc.state, keyed);
  // Onto another key, off the clip, a key that is not there, a weight that is not finite: nothing changes.
  expect_rejected(doc.state, edit_morph_keys({{{kFace, kBlink, 0.5}, 1.0, 0.5}}, "Onto"));
  expect_rejected(doc.state, edit_morph_keys({{{kFace, kBlink, 0.5}, 9.0, 0.5}}, "Off"));
  expect_rejected(doc.state, edit_morph_keys({{{kFace, kBlink, 0.6}, 0.5, 0.5}}, "Missing"));
  expect_rejected(doc.state, edit_morph_keys({{{kFace, kSmile, 0.5}, 0.5, 0.5}}, "Unkeyed target"));
  expect_rejected(doc.state, edit_morph_keys({{{kFace, kBlink, 0.5}, 0.5, std::nan("")}}, "NaN"));
  // Two keys swapped in one edit is no collision.
  h.execute(doc.state, edit_morph_keys({{{kFace, kBlink, 0.0}, 0.5, 0.2}, {{kFace, kBlink, 0.5}, 0.0, 0.8}}, "Swap"));
  EXPECT_EQ(find_morph_track(doc.state, kFace, kBlink)->keys, (std::vector<WeightKey>{{0.0, 0.8}, {0.5, 0.2}, {1.0, 0.4}}));
}

#include "kinema/document/commands.h"

#include <gtest/gtest.h>

#include <cmath>

#include "editor_test_rig.h"
#include "kinema/runtime/error.h"

using namespace kinema;

namespace {

Document chain_document() { return make_document(kinema_test::chain_rig()); }

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

}  // namespace

TEST(Commands, SetAnglesClampsIntoTheBonesLimits) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_limits(1, Eigen::Vector3d(-10, -20, -30), Eigen::Vector3d(10, 20, 30)));
  history.execute(doc.state, set_angles(1, Eigen::Vector3d(50, -50, 5)));
  EXPECT_EQ(doc.state.skeleton[1].xzx, Eigen::Vector3d(10, -20, 5));
}

TEST(Commands, RejectedCommandLeavesTheStateUntouched) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_angles(0, Eigen::Vector3d(1, 2, 3)));
  const DocumentState before = doc.state;
  EXPECT_THROW(history.execute(doc.state, set_angles(7, kZero)), Error);
  EXPECT_THROW(history.execute(doc.state, set_angles(0, Eigen::Vector3d(NAN, 0, 0))), Error);
  EXPECT_THROW(history.execute(doc.state, set_limits(0, Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(1, 0, 0))), Error);
  EXPECT_EQ(doc.state, before);
  EXPECT_EQ(history.undo_depth(), 1u);
}

TEST(Commands, SetLimitsReclampsThePoseAndTheKeys) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_angles(2, Eigen::Vector3d(0, 80, 0)));
  history.execute(doc.state, insert_keys({2}, {Eigen::Vector3d(0, -70, 0)}, 0.5));
  history.execute(doc.state, set_angles(2, Eigen::Vector3d(0, 80, 0)));
  history.execute(doc.state, set_limits(2, Eigen::Vector3d(-1e9, -45, -1e9), Eigen::Vector3d(1e9, 45, 1e9)));
  EXPECT_EQ(doc.state.skeleton[2].xzx[1], 45.0);
  EXPECT_EQ(doc.state.clip().tracks.at(0).keys.at(0).second[1], -45.0);
}

TEST(Commands, LockHoldsAnAngleAndFreeReleasesIt) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, lock_angle(0, 1, 30.0));
  EXPECT_EQ(doc.state.skeleton[0].xzx[1], 30.0);
  history.execute(doc.state, set_angles(0, Eigen::Vector3d(0, -60, 0)));
  EXPECT_EQ(doc.state.skeleton[0].xzx[1], 30.0);
  history.execute(doc.state, free_angle(0, 1));
  history.execute(doc.state, set_angles(0, Eigen::Vector3d(0, -60, 0)));
  EXPECT_EQ(doc.state.skeleton[0].xzx[1], -60.0);
  EXPECT_TRUE(std::isinf(doc.state.skeleton[0].xzx_max[1]));
}

TEST(Commands, InsertKeysReplacesAKeyAtTheSameTime) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0, 1}, {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)}, 0.25));
  history.execute(doc.state, insert_keys({0}, {Eigen::Vector3d(5, 0, 0)}, 0.25));
  ASSERT_EQ(doc.state.clip().tracks.size(), 2u);
  ASSERT_EQ(doc.state.clip().tracks[0].keys.size(), 1u);
  EXPECT_EQ(doc.state.clip().tracks[0].keys[0].second[0], 5.0);
  EXPECT_EQ(doc.state.clip().tracks[1].keys[0].second[0], 2.0);
}

TEST(Commands, InsertKeysRejectsATimeOutsideTheClip) {
  Document doc = chain_document();
  History history;
  EXPECT_THROW(history.execute(doc.state, insert_keys({0}, {kZero}, doc.state.clip().length + 0.5)), Error);
  EXPECT_THROW(history.execute(doc.state, insert_keys({0}, {kZero}, -0.1)), Error);
  EXPECT_TRUE(doc.state.clip().tracks.empty());
}

TEST(Commands, MoveKeysShiftsSeveralKeysTogether) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_clip_length(4.0));
  history.execute(doc.state, insert_keys({0, 1}, {kZero, kZero}, 1.0));
  history.execute(doc.state, insert_keys({0}, {kZero}, 2.0));
  history.execute(doc.state, move_keys({{0, 1.0}, {1, 1.0}}, 0.5));
  EXPECT_EQ(doc.state.clip().tracks[0].keys[0].first, 1.5);
  EXPECT_EQ(doc.state.clip().tracks[0].keys[1].first, 2.0);
  EXPECT_EQ(doc.state.clip().tracks[1].keys[0].first, 1.5);
}

TEST(Commands, MoveKeysRefusesToStackTwoKeysAtOneTime) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0}, {kZero}, 0.25));
  history.execute(doc.state, insert_keys({0}, {kZero}, 0.5));
  EXPECT_THROW(history.execute(doc.state, move_keys({{0, 0.25}}, 0.25)), Error);
  EXPECT_EQ(doc.state.clip().tracks[0].keys[0].first, 0.25);
}

TEST(Commands, DeletingTheLastKeyRemovesTheTrackAndKeepsItsPose) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(0, 12, 0)}, 0.5));
  history.execute(doc.state, delete_keys({{1, 0.5}}));
  EXPECT_TRUE(doc.state.clip().tracks.empty());
  EXPECT_EQ(doc.state.skeleton[1].xzx[1], 12.0);
  EXPECT_THROW(history.execute(doc.state, delete_keys({{1, 0.5}})), Error);
}

TEST(Commands, ClipLengthCannotCutOffKeys) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_clip_length(3.0));
  history.execute(doc.state, insert_keys({0}, {kZero}, 2.5));
  EXPECT_THROW(history.execute(doc.state, set_clip_length(2.0)), Error);
  EXPECT_THROW(history.execute(doc.state, set_clip_length(0.0)), Error);
  history.execute(doc.state, set_clip_length(2.5));
  EXPECT_EQ(doc.state.clip().length, 2.5);
}

TEST(Commands, InterpolationIsSetPerTrack) {
  Document doc = chain_document();
  History history;
  EXPECT_THROW(history.execute(doc.state, set_interpolation(0, Interpolation::Step)), Error);
  history.execute(doc.state, insert_keys({0, 1}, {kZero, kZero}, 0.0));
  history.execute(doc.state, set_interpolation(1, Interpolation::Step));
  EXPECT_EQ(doc.state.clip().tracks[0].interpolation, Interpolation::CatmullRom);
  EXPECT_EQ(doc.state.clip().tracks[1].interpolation, Interpolation::Step);
}

TEST(Commands, IkTargetsAreAddedPinnedMovedAndRemoved) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, add_ik_target(2, Eigen::Vector3d(3, 0, 0)));
  EXPECT_THROW(history.execute(doc.state, add_ik_target(2, kZero)), Error);
  history.execute(doc.state, add_ik_target(1, Eigen::Vector3d(2, 0, 0)));
  history.execute(doc.state, set_target_pinned(1, true));
  history.execute(doc.state, move_ik_target(0, Eigen::Vector3d(2, 1, 0)));
  EXPECT_TRUE(doc.state.targets[1].pinned);
  EXPECT_EQ(doc.state.targets[0].position, Eigen::Vector3d(2, 1, 0));
  history.execute(doc.state, remove_ik_target(0));
  ASSERT_EQ(doc.state.targets.size(), 1u);
  EXPECT_EQ(doc.state.targets[0].bone, 1);
}

TEST(History, UndoRestoresTheExactPreviousStateAtEveryStep) {
  Document doc = chain_document();
  History history;
  const std::vector<Command> commands = {
      set_angles(0, Eigen::Vector3d(0.1, 0.2, 0.3)),
      set_limits(0, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.15, 0.15, 0.15)),
      insert_keys({0, 2}, {Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(1.0 / 3.0, 0, 0)}, 0.3),
      move_keys({{2, 0.3}}, 0.1),
      set_interpolation(2, Interpolation::Linear),
      add_ik_target(2, Eigen::Vector3d(2.5, 0.5, 0)),
      reset_pose(),
      delete_keys({{0, 0.3}}),
  };
  std::vector<DocumentState> states = {doc.state};
  for (const Command& command : commands) {
    history.execute(doc.state, command);
    history.end_gesture();
    states.push_back(doc.state);
  }
  for (std::size_t i = states.size() - 1; i > 0; --i) {
    ASSERT_TRUE(history.undo(doc.state));
    EXPECT_EQ(doc.state, states[i - 1]) << "after undoing " << commands[i - 1].label;
  }
  EXPECT_FALSE(history.undo(doc.state));
}

TEST(History, RedoReturnsToTheExactStateAfterTheCommand) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_angles(1, Eigen::Vector3d(0.7, -0.1, 1e-17)));
  const DocumentState after = doc.state;
  history.undo(doc.state);
  ASSERT_TRUE(history.redo(doc.state));
  EXPECT_EQ(doc.state, after);
}

TEST(History, ANewCommandDropsTheRedoList) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_angles(1, Eigen::Vector3d(1, 0, 0)));
  history.undo(doc.state);
  history.execute(doc.state, set_angles(2, Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(history.redo_depth(), 0u);
  EXPECT_FALSE(history.redo(doc.state));
}

TEST(History, AGestureIsOneUndoStepWhateverItsFrameCount) {
  Document doc = chain_document();
  History history;
  const DocumentState start = doc.state;
  for (int frame = 1; frame <= 10; ++frame) history.execute(doc.state, set_angles(0, Eigen::Vector3d(0, frame, 0)));
  history.end_gesture();
  EXPECT_EQ(history.undo_depth(), 1u);
  EXPECT_EQ(doc.state.skeleton[0].xzx[1], 10.0);
  history.undo(doc.state);
  EXPECT_EQ(doc.state, start);
}

TEST(History, TracksUnsavedChanges) {
  Document doc = chain_document();
  History history;
  EXPECT_FALSE(history.dirty());
  history.execute(doc.state, set_angles(0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(history.dirty());
  history.mark_saved();
  EXPECT_FALSE(history.dirty());
  history.undo(doc.state);
  EXPECT_TRUE(history.dirty());
  history.redo(doc.state);
  EXPECT_FALSE(history.dirty());
}

TEST(ClipCommands, EachClipKeepsItsOwnKeysAndLength) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0}, {Eigen::Vector3d(0, 10, 0)}, 0.5));
  history.execute(doc.state, add_clip("wave", 3.0));
  EXPECT_EQ(doc.state.current, 1);
  EXPECT_TRUE(doc.state.clip().tracks.empty());
  history.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(0, 20, 0)}, 2.5));
  history.execute(doc.state, set_clip_length(2.75));
  history.execute(doc.state, choose_clip(0));
  ASSERT_EQ(doc.state.clip().tracks.size(), 1u);
  EXPECT_EQ(doc.state.clip().tracks[0].bone, 0);
  EXPECT_EQ(doc.state.clip().length, 1.0);
  EXPECT_EQ(doc.state.clips[1].length, 2.75);
  ASSERT_EQ(doc.state.clips[1].tracks.size(), 1u);
  EXPECT_EQ(doc.state.clips[1].tracks[0].keys[0].first, 2.5);
}

TEST(ClipCommands, RenameDuplicateAndDeleteAreUndoneExactly) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0, 2}, {Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(5, 0, 0)}, 0.25));
  const DocumentState start = doc.state;
  history.execute(doc.state, rename_clip(0, "walk"));
  history.execute(doc.state, duplicate_clip(0, "walk 2"));
  EXPECT_EQ(doc.state.current, 1);
  EXPECT_EQ(doc.state.clips[1].name, "walk 2");
  EXPECT_EQ(doc.state.clips[1].tracks.size(), 2u);
  history.execute(doc.state, delete_keys({{0, 0.25}}));
  EXPECT_EQ(doc.state.clips[0].tracks.size(), 2u) << "editing the copy leaves the original";
  history.execute(doc.state, delete_clip(0));
  ASSERT_EQ(doc.state.clips.size(), 1u);
  EXPECT_EQ(doc.state.clip().name, "walk 2");
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(history.undo(doc.state));
  EXPECT_EQ(doc.state, start);
}

TEST(ClipCommands, RejectBadNamesMissingClipsAndTheLastClip) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, add_clip("run", 1.0));
  const DocumentState before = doc.state;
  EXPECT_THROW(history.execute(doc.state, add_clip("run", 1.0)), Error);
  EXPECT_THROW(history.execute(doc.state, add_clip("", 1.0)), Error);
  EXPECT_THROW(history.execute(doc.state, add_clip("jump", 0.0)), Error);
  EXPECT_THROW(history.execute(doc.state, rename_clip(0, "run")), Error);
  EXPECT_THROW(history.execute(doc.state, duplicate_clip(5, "copy")), Error);
  EXPECT_THROW(history.execute(doc.state, choose_clip(-1)), Error);
  EXPECT_EQ(doc.state, before);
  history.execute(doc.state, delete_clip(1));
  EXPECT_THROW(history.execute(doc.state, delete_clip(0)), Error);
  EXPECT_EQ(doc.state.clips.size(), 1u);
}

TEST(ClipCommands, SwitchingClipsDropsThePoseOverridesOfTheOldOne) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0}, {kZero}, 0.0));
  history.execute(doc.state, set_angles(0, Eigen::Vector3d(0, 30, 0)));
  ASSERT_TRUE(doc.state.posed[0]);
  history.execute(doc.state, add_clip("other", 1.0));
  EXPECT_FALSE(doc.state.posed[0]);
}

namespace {

IkTarget goals_with_everything() {
  IkTarget goals;
  goals.oriented = true;
  goals.orientation = Eigen::Vector4d(0.5, 0.5, -0.5, 0.5);
  goals.has_pole = true;
  goals.pole = Eigen::Vector3d(1, 2, 3);
  goals.chain = 2;
  goals.position_weight = 0.5;
  goals.rotation_weight = 0.25;
  return goals;
}

}  // namespace

TEST(Commands, SetTargetGoalsIsOneUndoStepAndKeepsThePosition) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, add_ik_target(2, Eigen::Vector3d(2.5, 0.5, 0)));
  const DocumentState before = doc.state;
  history.execute(doc.state, set_target_goals(0, goals_with_everything(), "goals"));
  const IkTarget& t = doc.state.targets[0];
  EXPECT_EQ(t.bone, 2);
  EXPECT_EQ(t.position, Eigen::Vector3d(2.5, 0.5, 0));
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.orientation, Eigen::Vector4d(0.5, 0.5, -0.5, 0.5));
  EXPECT_TRUE(t.has_pole);
  EXPECT_EQ(t.pole, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.chain, 2);
  EXPECT_EQ(t.position_weight, 0.5);
  EXPECT_EQ(t.rotation_weight, 0.25);
  EXPECT_EQ(history.undo_depth(), 2u);
  history.undo(doc.state);
  EXPECT_EQ(doc.state, before);
}

TEST(Commands, SetTargetGoalsRejectsBadGoals) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, add_ik_target(2, Eigen::Vector3d(2.5, 0.5, 0)));
  const DocumentState before = doc.state;
  IkTarget goals = goals_with_everything();
  goals.orientation = Eigen::Vector4d(1, 1, 0, 0);
  EXPECT_THROW(history.execute(doc.state, set_target_goals(0, goals, "goals")), Error);
  goals = goals_with_everything();
  goals.chain = 4;  // bone 2 has 3 bones up to its root
  EXPECT_THROW(history.execute(doc.state, set_target_goals(0, goals, "goals")), Error);
  goals = goals_with_everything();
  goals.rotation_weight = -1;
  EXPECT_THROW(history.execute(doc.state, set_target_goals(0, goals, "goals")), Error);
  goals = goals_with_everything();
  goals.pole.x() = NAN;
  EXPECT_THROW(history.execute(doc.state, set_target_goals(0, goals, "goals")), Error);
  EXPECT_THROW(history.execute(doc.state, set_target_goals(1, goals_with_everything(), "goals")), Error);
  EXPECT_EQ(doc.state, before);
}

TEST(KeyValueCommands, SetKeyValuesChangesOnlyTheNamedAnglesAndUndoesExactly) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(1, 2, 3)}, 0.5));
  const DocumentState before = doc.state;
  history.execute(doc.state, set_key_values({{{{1, 0.5}, 1}, 40.0}, {{{1, 0.5}, 2}, -7.5}}));
  EXPECT_EQ(doc.state.clip().tracks.at(0).keys.at(0).second, Eigen::Vector3d(1, 40, -7.5));
  history.undo(doc.state);
  EXPECT_EQ(doc.state, before);
}

TEST(KeyValueCommands, SetKeyValuesClampsIntoTheBonesLimitsForThatAngle) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, set_limits(1, Eigen::Vector3d(-10, -20, -30), Eigen::Vector3d(10, 20, 30)));
  history.execute(doc.state, insert_keys({1}, {kZero}, 0.0));
  history.execute(doc.state, set_key_values({{{{1, 0.0}, 0}, 50.0}, {{{1, 0.0}, 1}, -90.0}, {{{1, 0.0}, 2}, 12.0}}));
  EXPECT_EQ(doc.state.clip().tracks.at(0).keys.at(0).second, Eigen::Vector3d(10, -20, 12));
}

TEST(KeyValueCommands, SetKeyValuesRejectsMissingKeysBadAnglesAndNonFiniteValues) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({1}, {kZero}, 0.5));
  const DocumentState before = doc.state;
  EXPECT_THROW(history.execute(doc.state, set_key_values({{{{1, 0.25}, 0}, 1.0}})), Error);  // no key there
  EXPECT_THROW(history.execute(doc.state, set_key_values({{{{2, 0.5}, 0}, 1.0}})), Error);   // no track
  EXPECT_THROW(history.execute(doc.state, set_key_values({{{{1, 0.5}, 3}, 1.0}})), Error);
  EXPECT_THROW(history.execute(doc.state, set_key_values({{{{1, 0.5}, 0}, 5.0}, {{{1, 0.5}, 1}, NAN}})), Error);
  EXPECT_EQ(doc.state, before);
}

TEST(KeyValueCommands, ADragThatRetimesAndRevaluesIsOneUndoStep) {
  Document doc = chain_document();
  History history;
  history.execute(doc.state, insert_keys({0}, {Eigen::Vector3d(0, 10, 0)}, 0.2));
  const DocumentState before = doc.state;
  // Three frames of one drag, as the curve view issues them: each from the state before it.
  for (int frame = 1; frame <= 3; ++frame) {
    const double dt = 0.1 * frame, dv = 5.0 * frame;
    history.execute(doc.state, combine("Drag", "curve-drag",
                                       {move_keys({{0, 0.2}}, dt), set_key_values({{{{0, 0.2 + dt}, 1}, 10 + dv}})}));
  }
  history.end_gesture();
  ASSERT_EQ(doc.state.clip().tracks.at(0).keys.size(), 1u);
  EXPECT_DOUBLE_EQ(doc.state.clip().tracks[0].keys[0].first, 0.5);
  EXPECT_EQ(doc.state.clip().tracks[0].keys[0].second[1], 25.0);
  EXPECT_EQ(history.undo_depth(), 2u);
  history.undo(doc.state);
  EXPECT_EQ(doc.state, before);
}

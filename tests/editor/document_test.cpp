#include "kinema/document/document.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "editor_test_rig.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace kinema;

namespace {

Document chain_document() { return make_document(kinema_test::chain_rig()); }

Eigen::Vector3d tip_of(const Document& doc, int bone) {
  Skeleton skeleton;
  Transforms T;
  shown_pose(doc, skeleton, T);
  return T[bone] * skeleton[bone].rest_T * Eigen::Vector3d(skeleton[bone].length, 0, 0);
}

// A document with something in every field that the file stores.
Document busy_document() {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, set_clip_length(2.0));
  h.execute(doc.state, set_limits(0, Eigen::Vector3d(-10, -1.0 / 3.0, -1e300), Eigen::Vector3d(10, 0.1, 1e300)));
  h.execute(doc.state, free_angle(0, 2));
  h.execute(doc.state, insert_keys({0, 1}, {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(std::sqrt(2.0), 0, 0)}, 0.1));
  h.execute(doc.state, insert_keys({1}, {Eigen::Vector3d(1.0 / 7.0, 0, 0)}, 1.9));
  h.execute(doc.state, set_interpolation(1, Interpolation::Step));
  h.execute(doc.state, set_angles(1, Eigen::Vector3d(0, M_PI, 0)));
  h.execute(doc.state, add_ik_target(2, Eigen::Vector3d(2.1, 0.3, -1e-9)));
  h.execute(doc.state, set_target_pinned(0, true));
  doc.time = 0.7;
  doc.loop = false;
  doc.speed = 0.5;
  doc.camera.yaw = 12.345678901234567;
  doc.display.wireframe = true;
  doc.display.skinning = SkinningMethod::Dqs;
  doc.ik_solver = "pgd";
  doc.ik_iterations = 7;
  return doc;
}

}  // namespace

TEST(ShownPose, ATrackDrivesItsBoneAtThePlayhead) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, insert_keys({0}, {Eigen::Vector3d::Zero()}, 0.0));
  h.execute(doc.state, insert_keys({0}, {Eigen::Vector3d(0, 90, 0)}, 1.0));
  h.execute(doc.state, set_interpolation(0, Interpolation::Linear));
  doc.time = 0.5;
  // Bend 45° about z at the root: the tip of the unit bone goes to (cos 45°, sin 45°, 0).
  const Eigen::Vector3d tip = tip_of(doc, 0);
  EXPECT_NEAR(tip.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(tip.y(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(tip.z(), 0.0, 1e-12);
}

TEST(ShownPose, APosedBoneIgnoresItsTrackUntilKeyed) {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, insert_keys({0}, {Eigen::Vector3d::Zero()}, 0.0));
  h.execute(doc.state, set_angles(0, Eigen::Vector3d(0, 90, 0)));
  doc.time = 0.5;
  EXPECT_NEAR(tip_of(doc, 0).y(), 1.0, 1e-12);
  h.execute(doc.state, revert_to_keys());
  EXPECT_NEAR(tip_of(doc, 0).y(), 0.0, 1e-12);
}

TEST(ShownPose, PlayheadLoopsOrStopsAtTheEnd) {
  Document doc = chain_document();
  doc.state.clip().length = 2.0;
  doc.time = 1.5;
  bool playing = true;
  EXPECT_DOUBLE_EQ(advance_playhead(doc, 1.0, playing), 0.5);
  EXPECT_TRUE(playing);
  doc.loop = false;
  EXPECT_DOUBLE_EQ(advance_playhead(doc, 1.0, playing), 2.0);
  EXPECT_FALSE(playing);
}

TEST(DocumentFile, SavingAndReadingBackGivesTheSameDocument) {
  const Document doc = busy_document();
  const std::string path = kinema_test::scratch_dir("document_roundtrip") + "/busy.kinema";
  Document back = chain_document();
  document_from_json(document_to_json(doc, path), path, back);
  EXPECT_EQ(back.state, doc.state);
  EXPECT_EQ(back.time, doc.time);
  EXPECT_EQ(back.loop, doc.loop);
  EXPECT_EQ(back.speed, doc.speed);
  EXPECT_EQ(back.camera.yaw, doc.camera.yaw);
  EXPECT_EQ(back.camera.target, doc.camera.target);
  EXPECT_EQ(back.display.wireframe, true);
  EXPECT_EQ(back.display.skinning, SkinningMethod::Dqs);
  EXPECT_EQ(back.ik_solver, "pgd");
  EXPECT_EQ(back.ik_iterations, 7);
  EXPECT_TRUE(std::isinf(back.state.skeleton[0].xzx_max[2]));
}

TEST(DocumentFile, RigIsReferencedRelativeToTheDocument) {
  const std::string text = document_to_json(chain_document(), "/tmp/a/b/doc.kinema");
  const std::string expected = std::filesystem::absolute("chain.json").lexically_relative("/tmp/a/b").generic_string();
  EXPECT_NE(text.find("\"rig\": \"" + expected + "\""), std::string::npos) << text;
}

namespace {

// The text of a good document with `from` replaced by `to` once.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = document_to_json(busy_document(), "doc.kinema");
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void expect_rejected(const std::string& text, const std::string& place) {
  Document doc = chain_document();
  const DocumentState before = doc.state;
  try {
    document_from_json(text, "doc.kinema", doc);
    ADD_FAILURE() << "accepted a document with a bad " << place;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "doc.kinema");
    EXPECT_NE(e.place().find(place), std::string::npos) << e.what();
  }
  EXPECT_EQ(doc.state, before);
}

}  // namespace

TEST(DocumentFile, RejectsTextThatIsNotJson) { expect_rejected("{\"format\": ", "byte"); }

TEST(DocumentFile, RejectsAnotherFormat) { expect_rejected(edited("kinema-document", "something-else"), "format"); }

// Found by the kinema_document fuzz target: a format that is not a string threw
// the JSON library's type error instead of Kinema's.
TEST(DocumentFile, RejectsAFormatThatIsNotAString) {
  expect_rejected(edited("\"kinema-document\"", "false"), "format");
  expect_rejected("{\"version\": 2}", "format");
}

TEST(DocumentFile, RejectsABoneNameTheRigLacks) { expect_rejected(edited("\"bone1\"", "\"elbow\""), "bones[1].name"); }

TEST(DocumentFile, RejectsAnglesOutsideTheirLimits) {
  Document doc = busy_document();
  doc.state.skeleton[0].xzx[0] = 11;  // limits are ±10
  expect_rejected(document_to_json(doc, "doc.kinema"), "bones[0].xzx");
}

TEST(DocumentFile, RejectsTwoKeysAtOneTime) {
  Document doc = busy_document();
  doc.state.clip().tracks[1].keys[1].first = doc.state.clip().tracks[1].keys[0].first;
  expect_rejected(document_to_json(doc, "doc.kinema"), "clips[0].tracks[1].keys");
}

TEST(DocumentFile, RejectsATrackOfAMissingBone) {
  Document doc = busy_document();
  doc.state.clip().tracks[1].bone = 9;
  expect_rejected(document_to_json(doc, "doc.kinema"), "clips[0].tracks[1].bone");
}

TEST(DocumentFile, RejectsAnUnknownInterpolation) { expect_rejected(edited("\"step\"", "\"cubic\""), "clips[0].tracks[1].interpolation"); }

TEST(DocumentFile, RejectsAKeyAfterTheClipEnd) { expect_rejected(edited("\"length\": 2.0", "\"length\": 1.0"), "clips[0].tracks[1].keys[1].t"); }

TEST(DocumentFile, RejectsAnAbsoluteRigPath) {
  const std::string dir = kinema_test::scratch_dir("document_absolute_rig");
  const std::string path = dir + "/doc.kinema";
  write_file_atomically(path, R"({"format": "kinema-document", "version": 1, "rig": "/etc/passwd.json"})");
  try {
    open_document(path);
    ADD_FAILURE() << "opened a document naming an absolute rig path";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "rig");
  }
}

TEST(DocumentFile, AFailedSaveKeepsTheDocumentAndTheTarget) {
  const std::string dir = kinema_test::scratch_dir("document_failed_save");
  const std::string target = dir + "/taken.kinema";
  std::filesystem::create_directories(target + "/inside");  // a folder cannot be replaced by a file
  Document doc = busy_document();
  doc.path = dir + "/old.kinema";
  const DocumentState before = doc.state;
  EXPECT_THROW(save_document(doc, target), Error);
  EXPECT_EQ(doc.path, dir + "/old.kinema");
  EXPECT_EQ(doc.state, before);
  EXPECT_TRUE(std::filesystem::is_directory(target + "/inside"));
  std::size_t leftovers = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) leftovers += entry.path() != target;
  EXPECT_EQ(leftovers, 0u);
}

TEST(DocumentFile, ACourseRigSavedAndReopenedIsTheSameDocument) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  Document doc = open_document(rig);
  History h;
  h.execute(doc.state, set_angles(2, Eigen::Vector3d(0.25, -3.5, 1.0 / 3.0)));
  h.execute(doc.state, add_ik_target(6, Eigen::Vector3d(0.1, 0.2, 0.3)));
  const std::string path = kinema_test::scratch_dir("document_reopen") + "/arm.kinema";
  save_document(doc, path);
  const Document back = open_document(path);
  EXPECT_EQ(back.state, doc.state);
  EXPECT_EQ(back.path, path);
  EXPECT_FALSE(back.state.clip().tracks.empty());  // the rig's fk_animation became editable keys
}

namespace {

// The chain document with a target on bone 2 that has every goal.
Document document_with_target_goals() {
  Document doc = chain_document();
  History h;
  h.execute(doc.state, add_ik_target(2, Eigen::Vector3d(2.1, 0.3, -1e-9)));
  IkTarget goals;
  goals.oriented = true;
  goals.orientation = Eigen::Vector4d(std::sqrt(0.5), 0, std::sqrt(0.5), 0);
  goals.has_pole = true;
  goals.pole = Eigen::Vector3d(1.0 / 3.0, 2, -1);
  goals.chain = 2;
  goals.position_weight = 0.75;
  goals.rotation_weight = 0.1;
  h.execute(doc.state, set_target_goals(0, goals, "goals"));
  return doc;
}

// Its text with one member of the target replaced.
std::string with_target_member(const char* key, const nlohmann::json& value) {
  nlohmann::json root = nlohmann::json::parse(document_to_json(document_with_target_goals(), "doc.kinema"));
  root["ik_targets"][0][key] = value;
  return root.dump();
}

}  // namespace

TEST(DocumentFile, TargetGoalsSurviveSavingAndReading) {
  const Document doc = document_with_target_goals();
  Document back = chain_document();
  document_from_json(document_to_json(doc, "doc.kinema"), "doc.kinema", back);
  EXPECT_EQ(back.state, doc.state);
  ASSERT_EQ(back.state.targets.size(), 1u);
  EXPECT_TRUE(back.state.targets[0].oriented);
  EXPECT_EQ(back.state.targets[0].pole, Eigen::Vector3d(1.0 / 3.0, 2, -1));
  EXPECT_EQ(back.state.targets[0].chain, 2);
  EXPECT_EQ(back.state.targets[0].rotation_weight, 0.1);
}

TEST(DocumentFile, ATargetWrittenBeforeGoalsExistedReadsAsAPlainTarget) {
  // A document of the previous writer: ik_targets entries with bone, position
  // and pinned only.
  nlohmann::json root = nlohmann::json::parse(document_to_json(document_with_target_goals(), "doc.kinema"));
  for (auto& t : root["ik_targets"])
    for (const char* key : {"orientation", "pole", "chain", "weights"}) t.erase(key);
  Document back = chain_document();
  document_from_json(root.dump(), "doc.kinema", back);
  ASSERT_EQ(back.state.targets.size(), 1u);
  const IkTarget& t = back.state.targets[0];
  EXPECT_EQ(t.bone, 2);
  EXPECT_EQ(t.position, Eigen::Vector3d(2.1, 0.3, -1e-9));
  EXPECT_FALSE(t.oriented);
  EXPECT_FALSE(t.has_pole);
  EXPECT_EQ(t.chain, 0);
  EXPECT_EQ(t.position_weight, 1.0);
  EXPECT_EQ(t.rotation_weight, 1.0);
}

TEST(DocumentFile, RejectsANonUnitTargetOrientation) {
  expect_rejected(with_target_member("orientation", {0.5, 0.5, 0.5, 0.6}), "ik_targets[0].orientation");
}

TEST(DocumentFile, RejectsATargetChainLongerThanTheWayToTheRoot) {
  expect_rejected(with_target_member("chain", 4), "ik_targets[0].chain");
}

TEST(DocumentFile, RejectsANegativeTargetWeight) {
  expect_rejected(with_target_member("weights", {1.0, -0.5}), "ik_targets[0].weights");
}

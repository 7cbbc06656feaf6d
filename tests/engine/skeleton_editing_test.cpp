// Skeleton editing (commands.h, skeleton_commands.cpp): joints and tips move
// as Blender's Edit Mode moves them and the bind follows, bones are added,
// renamed, reparented, symmetrised and deleted with their keys and targets
// (a rig's own bone giving its weights to its parent, and the others' kept
// exactly), every edit undoes exactly, the .kinema file keeps it bit for bit
// and names a tampered one, and a glTF rig with an added, reparented or
// deleted bone still plays its clip and exports.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <tuple>
#include <utility>

#include "kinema/document/bake_clip.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/document/opened_file.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/bounding_box_diagonal.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/morph_targets.h"
#include "test_assets.h"

namespace {

using kinema::Bone;
using kinema::Document;
using kinema::History;

Document figure() { return kinema::open_document(kinema_test::source_path("assets/default/figure.json")); }

// The figure copied into `dir`, so that a document saved there names its rig beside it.
Document figure_in(const std::string& dir) {
  for (const char* ext : {".json", ".ply", ".dmat"})
    std::filesystem::copy_file(kinema_test::source_path(std::string("assets/default/figure") + ext),
                               dir + "/figure" + ext, std::filesystem::copy_options::overwrite_existing);
  return kinema::open_document(dir + "/figure.json");
}

int bone(const Document& doc, const std::string& name) {
  for (std::size_t b = 0; b < doc.state.skeleton.size(); ++b)
    if (doc.state.skeleton[b].name == name) return static_cast<int>(b);
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

Eigen::Vector3d joint(const Bone& b) { return b.rest_T.translation(); }
Eigen::Vector3d tip(const Bone& b) { return b.rest_T * Eigen::Vector3d(b.length, 0, 0); }

TEST(SkeletonEditing, MovingAJointKeepsTheTipMovesTheConnectedParentsTipAndTheBindFollows) {
  Document doc = figure();
  History history;
  const int thigh = bone(doc, "thigh_l"), shin = bone(doc, "shin_l");
  const Eigen::Vector3d knee = joint(doc.state.skeleton[shin]), ankle = tip(doc.state.skeleton[shin]);
  ASSERT_LT((tip(doc.state.skeleton[thigh]) - knee).norm(), 1e-12);  // the figure's leg is a connected chain
  const Eigen::Vector3d moved = knee + Eigen::Vector3d(0, 0.05, 0.03);
  const kinema::DocumentState before = doc.state;
  history.execute(doc.state, kinema::move_joint(shin, moved));
  const Bone& s = doc.state.skeleton[shin];
  EXPECT_LT((joint(s) - moved).norm(), 1e-15);
  EXPECT_LT((tip(s) - ankle).norm(), 1e-12);
  EXPECT_LT((tip(doc.state.skeleton[thigh]) - moved).norm(), 1e-12);
  EXPECT_LT((s.rest_T.linear().transpose() * s.rest_T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);

  // At rest the mesh stays where it is (T = I); bent, the shin turns about its new joint.
  const kinema::Model model = kinema::document_model(doc);
  kinema::Skeleton bent = model.skeleton;
  bent[shin].xzx = Eigen::Vector3d(0, 40, 0);
  const kinema::ModelPose pose = kinema::model_pose_of(model, bent);
  EXPECT_LT((pose.T[shin] * moved - moved).norm(), 1e-12);
  EXPECT_GT((pose.T[shin] * ankle - ankle).norm(), 0.1);
  Eigen::MatrixXd U;
  kinema::posed_mesh(model, kinema::model_pose_of(model, model.skeleton), kinema::SkinningMethod::Lbs, U);
  EXPECT_LT((U - model.V).cwiseAbs().maxCoeff(), 1e-12);  // the weights are kept

  history.undo(doc.state);
  EXPECT_TRUE(doc.state == before);
}

TEST(SkeletonEditing, MovingATipSetsTheLengthAndTurnsTheFrameByTheShortestArc) {
  Document doc = figure();
  History history;
  const int forearm = bone(doc, "forearm_l"), hand = bone(doc, "hand_l");
  const Bone old = doc.state.skeleton[forearm];
  const Eigen::Vector3d to = joint(old) + Eigen::Vector3d(0.1, 0.2, -0.05);
  history.execute(doc.state, kinema::move_tip(forearm, to));
  const Bone& now = doc.state.skeleton[forearm];
  EXPECT_NEAR(now.length, (to - joint(old)).norm(), 1e-15);
  EXPECT_LT((tip(now) - to).norm(), 1e-12);
  const Eigen::Matrix3d arc = Eigen::Quaterniond::FromTwoVectors(old.rest_T.linear().col(0), to - joint(old)).toRotationMatrix();
  EXPECT_LT((now.rest_T.linear() - arc * old.rest_T.linear()).norm(), 1e-12);
  EXPECT_LT((joint(doc.state.skeleton[hand]) - to).norm(), 1e-12);  // the connected hand came along
  EXPECT_THROW(history.execute(doc.state, kinema::move_tip(forearm, joint(now))), kinema::Error);  // no length
  EXPECT_THROW(history.execute(doc.state, kinema::move_joint(forearm, Eigen::Vector3d(NAN, 0, 0))), kinema::Error);
}

TEST(SkeletonEditing, AddedBonesCarryKeysAndTargetsAndDeletedTakeThemAlong) {
  Document doc = figure();
  History history;
  const kinema::DocumentState before = doc.state;
  const int hand = bone(doc, "hand_r");
  const Eigen::Vector3d end = tip(doc.state.skeleton[hand]);
  history.execute(doc.state, kinema::add_bone(hand, end, end + Eigen::Vector3d(-0.05, 0, 0), "finger"));
  history.execute(doc.state, kinema::add_bone(16, end + Eigen::Vector3d(-0.05, 0, 0), end + Eigen::Vector3d(-0.08, 0, 0),
                                              kinema::unused_bone_name(doc.state.skeleton, "finger")));
  ASSERT_EQ(doc.state.skeleton.size(), 18u);
  EXPECT_EQ(doc.state.skeleton[17].name, "finger.001");
  EXPECT_EQ(doc.state.skeleton[17].parent, 16);
  EXPECT_EQ(doc.state.skeleton[16].weight_index, -1);  // skins nothing until bound
  history.execute(doc.state, kinema::insert_keys({17}, {Eigen::Vector3d(0, 20, 0)}, 0.5));
  history.execute(doc.state, kinema::add_ik_target(17, end));
  EXPECT_THROW(history.execute(doc.state, kinema::add_bone(3, end, end, "zero")), kinema::Error);
  EXPECT_THROW(history.execute(doc.state, kinema::add_bone(3, end, end + Eigen::Vector3d(0, 1, 0), "head")), kinema::Error);

  // The first finger goes: the second takes its parent, its index and its keys.
  history.execute(doc.state, kinema::delete_bone(16, doc.rig));
  EXPECT_FALSE(doc.state.rig_bones);  // the rig's bones are all there
  EXPECT_FALSE(doc.state.weights);
  ASSERT_EQ(doc.state.skeleton.size(), 17u);
  EXPECT_EQ(doc.state.skeleton[16].name, "finger.001");
  EXPECT_EQ(doc.state.skeleton[16].parent, hand);
  ASSERT_NE(kinema::find_track(doc.state, 16), nullptr);
  EXPECT_EQ(doc.state.targets.back().bone, 16);
  // Rendering and posing a skeleton longer than the rig's skin.
  const kinema::Model model = kinema::document_model(doc);
  EXPECT_TRUE(model.skeleton_edited);
  Eigen::MatrixXd U;
  EXPECT_NO_THROW(kinema::posed_mesh(model, kinema::model_pose_at(model, 0, 0.5), kinema::SkinningMethod::Lbs, U));
  while (history.undo(doc.state)) {
  }
  EXPECT_TRUE(doc.state == before);
}

// The figure's dense weights with one bone's column given to another's.
Eigen::MatrixXd weights_given(const kinema::Model& rig, int from, int to) {
  Eigen::MatrixXd W = rig.W;
  W.col(rig.skeleton[to].weight_index) += W.col(rig.skeleton[from].weight_index);
  W.col(rig.skeleton[from].weight_index).setZero();
  return W;
}

TEST(SkeletonEditing, DeletingARigBoneGivesItsChildrenAndItsWeightsToItsParentAndKeepsTheOthersWeightsExactly) {
  Document doc = figure();
  History history;
  const kinema::DocumentState before = doc.state;
  const kinema::Model& rig = *doc.rig;
  const int upper = bone(doc, "upper_arm_l"), forearm = bone(doc, "forearm_l"), hand = bone(doc, "hand_l");
  history.execute(doc.state, kinema::insert_keys({forearm, hand}, {Eigen::Vector3d(0, 30, 0), Eigen::Vector3d(0, 10, 0)}, 0.5));
  history.execute(doc.state, kinema::add_ik_target(forearm, tip(doc.state.skeleton[forearm])));
  const std::size_t targets = doc.state.targets.size();
  history.execute(doc.state, kinema::delete_bone(forearm, doc.rig));

  ASSERT_EQ(doc.state.skeleton.size(), rig.skeleton.size() - 1);
  const int hand_now = hand - 1;  // the bones after the forearm shift down
  EXPECT_EQ(doc.state.skeleton[hand_now].name, "hand_l");
  EXPECT_EQ(doc.state.skeleton[hand_now].parent, upper);
  EXPECT_TRUE(doc.state.skeleton[hand_now].rest_T.matrix() == rig.skeleton[hand].rest_T.matrix());
  ASSERT_TRUE(doc.state.rig_bones);
  EXPECT_EQ(doc.state.rig_bones->document_bone[forearm], upper);
  EXPECT_EQ(doc.state.targets.size(), targets - 1);
  ASSERT_NE(kinema::find_track(doc.state, hand_now), nullptr);  // the hand's keys stay, the forearm's went
  for (const kinema::Track& t : doc.state.clip().tracks) EXPECT_NE(doc.state.skeleton[t.bone].name, "forearm_l");

  // The forearm's weights are the upper arm's: posed, the edited rig is the
  // rig with those weights and the forearm kept straight.
  const kinema::Model model = kinema::document_model(doc);
  EXPECT_TRUE(model.skeleton_edited);
  const Eigen::MatrixXd given = weights_given(rig, forearm, upper);
  for (Eigen::Index j = 0; j < rig.V.rows(); ++j) {
    if (rig.W(j, rig.skeleton[forearm].weight_index) == 0.0) {
      ASSERT_TRUE(model.W.row(j) == rig.W.row(j)) << "vertex " << j << " lost its exact weights";
    } else {
      ASSERT_LT((model.W.row(j) - given.row(j)).cwiseAbs().maxCoeff(), 1e-7) << j;  // painted rows are floats
    }
  }
  kinema::Skeleton posed = model.skeleton;
  posed[upper].xzx = Eigen::Vector3d(10, 35, -5);
  posed[hand_now].xzx = Eigen::Vector3d(0, 20, 0);
  kinema::Model reference = rig;
  reference.W = given;
  kinema::Skeleton reference_pose = rig.skeleton;
  reference_pose[upper].xzx = posed[upper].xzx;
  reference_pose[hand].xzx = posed[hand_now].xzx;
  Eigen::MatrixXd U, expected;
  kinema::posed_mesh(model, kinema::model_pose_of(model, posed), kinema::SkinningMethod::Lbs, U);
  kinema::posed_mesh(reference, kinema::model_pose_of(reference, reference_pose), kinema::SkinningMethod::Lbs, expected);
  EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-6 * kinema::bounding_box_diagonal(rig.V));
  const Eigen::RowVectorXd sums = model.W.rowwise().sum().transpose();
  EXPECT_LT((sums.array() - 1.0).abs().maxCoeff(), 1e-6);

  // A root's weights and children go to its first child.
  const int root = 0;
  ASSERT_EQ(doc.state.skeleton[root].parent, -1);
  int first_child = -1;
  for (std::size_t c = 0; c < doc.state.skeleton.size() && first_child < 0; ++c)
    if (doc.state.skeleton[c].parent == root) first_child = static_cast<int>(c);
  const std::string heir = doc.state.skeleton[first_child].name;
  history.execute(doc.state, kinema::delete_bone(root, doc.rig));
  EXPECT_EQ(doc.state.skeleton[bone(doc, heir)].parent, -1);
  EXPECT_EQ(doc.state.rig_bones->document_bone[0], bone(doc, heir));
  EXPECT_EQ(doc.state.rig_bones->document_bone[forearm], upper - 1);
  const kinema::Model rootless = kinema::document_model(doc);
  EXPECT_LT((rootless.W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-6);

  // A weighted bone with neither parent nor child has no bone to give its weights to.
  history.execute(doc.state, kinema::delete_bone(bone(doc, "shin_r"), doc.rig));
  EXPECT_THROW(history.execute(doc.state, kinema::delete_bone(bone(doc, "thigh_r"), doc.rig)), kinema::Error);

  // Down to one bone, which stays.
  while (history.undo(doc.state)) {
  }
  while (doc.state.skeleton.size() > 1) history.execute(doc.state, kinema::delete_bone(static_cast<int>(doc.state.skeleton.size()) - 1, doc.rig));
  EXPECT_THROW(history.execute(doc.state, kinema::delete_bone(0, doc.rig)), kinema::Error);
  const kinema::Model one = kinema::document_model(doc);
  EXPECT_LT((one.W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-6);
  while (history.undo(doc.state)) {
  }
  EXPECT_TRUE(doc.state == before);
}

TEST(SkeletonEditing, TheDocumentFileKeepsDeletedRigBones) {
  const std::string dir = kinema_test::scratch_dir("skeleton_deleted_file");
  Document doc = figure_in(dir);
  History history;
  history.execute(doc.state, kinema::delete_bone(bone(doc, "forearm_l"), doc.rig));
  history.execute(doc.state, kinema::add_bone(bone(doc, "hand_l"), Eigen::Vector3d(0.5, 1, 0), Eigen::Vector3d(0.6, 1, 0), "finger"));
  history.execute(doc.state, kinema::delete_bone(bone(doc, "spine"), doc.rig));
  const std::string path = dir + "/deleted.kinema";
  kinema::save_document(doc, path);
  const Document back = kinema::open_document(path);
  // The tables are the same rows over two loads of the rig (PaintedWeights::same_as also asks for one rig).
  kinema::DocumentState weights_aside = back.state;
  weights_aside.weights = doc.state.weights;
  EXPECT_TRUE(weights_aside == doc.state);
  ASSERT_TRUE(back.state.weights);
  for (int j = 0; j < doc.state.weights->vertex_count(); ++j) {
    const kinema::InfluenceSpan a = doc.state.weights->row(j), b = back.state.weights->row(j);
    ASSERT_EQ(a.size(), b.size()) << j;
    ASSERT_EQ(doc.state.weights->painted(j), back.state.weights->painted(j)) << j;
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_TRUE(a.first[k].bone == b.first[k].bone && a.first[k].weight == b.first[k].weight) << j;
  }
  EXPECT_TRUE(kinema::document_model(back).W == kinema::document_model(doc).W);

  // A file whose deleted bone is not the rig's, or whose heir is no bone, is named.
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\"name\": \"forearm_l\"", "\"name\": \"wing\""},
                                 {"\"heir\": \"upper_arm_l\"", "\"heir\": \"tail\""}}) {
    std::string tampered = text;
    ASSERT_NE(tampered.find(from), std::string::npos) << from;
    tampered.replace(tampered.find(from), from.size(), to);
    std::ofstream(dir + "/tampered.kinema") << tampered;
    try {
      kinema::open_document(dir + "/tampered.kinema");
      ADD_FAILURE() << "opened with " << to;
    } catch (const kinema::Error& e) {
      EXPECT_NE(e.place().find("deleted_rig_bones"), std::string::npos) << e.what();
    }
  }
}

TEST(SkeletonEditing, RenamingKeepsNamesUniqueAndNotEmpty) {
  Document doc = figure();
  History history;
  history.execute(doc.state, kinema::rename_bone(0, "hips"));
  EXPECT_EQ(doc.state.skeleton[0].name, "hips");
  EXPECT_THROW(history.execute(doc.state, kinema::rename_bone(1, "hips")), kinema::Error);
  EXPECT_THROW(history.execute(doc.state, kinema::rename_bone(1, "")), kinema::Error);
  EXPECT_THROW(history.execute(doc.state, kinema::rename_bone(99, "x")), kinema::Error);
}

TEST(SkeletonEditing, TheDocumentFileKeepsAnEditedSkeletonBitForBitAndNamesATamperedOne) {
  const std::string dir = kinema_test::scratch_dir("skeleton_editing_file");
  Document doc = figure_in(dir);
  History history;
  history.execute(doc.state, kinema::move_joint(bone(doc, "forearm_l"), Eigen::Vector3d(0.4, 1.3, 0.02)));
  history.execute(doc.state, kinema::rename_bone(0, "hips"));
  history.execute(doc.state, kinema::add_bone(3, Eigen::Vector3d(0, 1.8, 0), Eigen::Vector3d(0, 1.9, 0.05), "hat"));
  history.execute(doc.state, kinema::insert_keys({16}, {Eigen::Vector3d(10, 0, 0)}, 0.25));
  history.execute(doc.state, kinema::reparent_bone(bone(doc, "hand_r"), 16));  // a rig bone under an added one
  kinema::save_document(doc, dir + "/edited.kinema");
  const Document back = kinema::open_document(dir + "/edited.kinema");
  EXPECT_TRUE(back.state == doc.state);

  std::ifstream in(dir + "/edited.kinema");
  const nlohmann::json saved = nlohmann::json::parse(in);
  EXPECT_EQ(saved["bones"][0]["rig_name"], "pelvis");
  EXPECT_FALSE(saved["bones"][1].contains("rest"));  // untouched bones stay as they were written
  const auto fails = [&](const std::function<void(nlohmann::json&)>& tamper, const std::string& words) {
    nlohmann::json bad = saved;
    tamper(bad);
    std::ofstream(dir + "/bad.kinema") << bad.dump();
    try {
      kinema::open_document(dir + "/bad.kinema");
      ADD_FAILURE() << "opened; expected: " << words;
    } catch (const kinema::Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.kinema"), std::string::npos) << e.what();
    }
  };
  fails([](nlohmann::json& j) { j["bones"][16].erase("rest"); }, "lists 17 bones but the rig");
  fails([](nlohmann::json& j) { j["bones"][16]["rest"]["parent"] = 16; }, "must be -1 or another of the 17 bones");
  fails([](nlohmann::json& j) { j["bones"][16]["rest"]["parent"] = 17; }, "must be -1 or another of the 17 bones");
  fails([](nlohmann::json& j) { j["bones"][6]["rest"]["parent"] = 7; }, "parent cycle");  // hand_l hangs under it
  fails([](nlohmann::json& j) { j["bones"][16]["rest"]["T"][0] = 2.0; }, "is not a rotation");
  fails([](nlohmann::json& j) { j["bones"][16]["rest"]["length"] = 0; }, "must be positive");
  fails([](nlohmann::json& j) { j["bones"][16]["name"] = "spine"; }, "a second bone named \"spine\"");
  fails([](nlohmann::json& j) { j["bones"][0]["rig_name"] = "root"; }, "does not match bone \"pelvis\"");
}

TEST(SkeletonEditing, ReparentingKeepsTheRestChangesWhatTheBoneFollowsAndRefusesACycle) {
  Document doc = figure();
  History history;
  const kinema::DocumentState before = doc.state;
  const int hand = bone(doc, "hand_l"), forearm = bone(doc, "forearm_l"), neck = bone(doc, "neck"),
            head = bone(doc, "head"), spine = bone(doc, "spine");
  history.execute(doc.state, kinema::reparent_bone(hand, head));
  EXPECT_EQ(doc.state.skeleton[hand].parent, head);
  EXPECT_TRUE(doc.state.skeleton[hand].rest_T.matrix() == before.skeleton[hand].rest_T.matrix());
  const kinema::Model model = kinema::document_model(doc);
  EXPECT_TRUE(model.skeleton_edited);
  // The hand no longer follows the forearm but the head, which follows the neck.
  kinema::Skeleton bent = model.skeleton;
  bent[forearm].xzx = Eigen::Vector3d(0, 40, 0);
  EXPECT_LT((kinema::model_pose_of(model, bent).T[hand].matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  bent = model.skeleton;
  bent[neck].xzx = Eigen::Vector3d(10, 30, 0);
  const kinema::ModelPose pose = kinema::model_pose_of(model, bent);
  EXPECT_GT((pose.T[hand].matrix() - Eigen::Matrix4d::Identity()).norm(), 0.1);
  EXPECT_LT((pose.T[hand].matrix() - pose.T[head].matrix()).norm(), 1e-12);

  // Exported, the hand hangs under the head and poses as here.
  const std::string out = kinema_test::scratch_dir("skeleton_reparent_gltf") + "/reparented.glb";
  kinema::export_gltf(model, {0}, 30.0, out, kinema::gltf_export_source(model, doc.rig->path));
  const kinema::Model back = kinema::load_model(out);
  ASSERT_EQ(back.skeleton.size(), model.skeleton.size());
  ASSERT_GE(back.skeleton[hand].parent, 0);
  EXPECT_EQ(back.skeleton[back.skeleton[hand].parent].name, "head");

  EXPECT_THROW(history.execute(doc.state, kinema::reparent_bone(spine, hand)), kinema::Error);  // hand hangs under spine
  EXPECT_THROW(history.execute(doc.state, kinema::reparent_bone(hand, hand)), kinema::Error);
  EXPECT_THROW(history.execute(doc.state, kinema::reparent_bone(hand, 16)), kinema::Error);
  history.execute(doc.state, kinema::reparent_bone(hand, -1));
  EXPECT_EQ(doc.state.skeleton[hand].parent, -1);
  while (history.undo(doc.state)) {
  }
  EXPECT_TRUE(doc.state == before);
}

TEST(SkeletonEditing, SymmetrisingMirrorsJointsTipsParentsAndLimitsAndAddsTheMissingBones) {
  Document doc = figure();
  History history;
  const int forearm = bone(doc, "forearm_l"), hand = bone(doc, "hand_l"), forearm_r = bone(doc, "forearm_r"),
            hand_r = bone(doc, "hand_r");
  // Make the left arm unlike the right: a moved elbow, limits, and a finger.
  history.execute(doc.state, kinema::move_joint(forearm, joint(doc.state.skeleton[forearm]) + Eigen::Vector3d(0.02, -0.05, 0.04)));
  history.execute(doc.state, kinema::set_limits(forearm, Eigen::Vector3d(-10, -20, -30), Eigen::Vector3d(40, 50, 60)));
  const Eigen::Vector3d end = tip(doc.state.skeleton[hand]);
  history.execute(doc.state, kinema::add_bone(hand, end, end + Eigen::Vector3d(0.06, -0.02, 0.03),
                                              kinema::unused_bone_name(doc.state.skeleton, "hand_l")));
  const int finger = static_cast<int>(doc.state.skeleton.size()) - 1;
  ASSERT_EQ(doc.state.skeleton[finger].name, "hand_l.001");
  const kinema::DocumentState before = doc.state;

  history.execute(doc.state, kinema::symmetrise_bones({forearm, hand, finger}));
  const kinema::Skeleton& k = doc.state.skeleton;
  ASSERT_EQ(k.size(), before.skeleton.size() + 1);
  const int finger_r = finger + 1;
  EXPECT_EQ(k[finger_r].name, "hand_r.001");
  EXPECT_EQ(k[finger_r].parent, hand_r);
  EXPECT_EQ(k[finger_r].weight_index, -1);
  const Eigen::Vector3d S(-1, 1, 1);
  for (const auto& [left, right] : {std::pair{forearm, forearm_r}, {hand, hand_r}, {finger, finger_r}}) {
    EXPECT_LT((joint(k[right]) - joint(k[left]).cwiseProduct(S)).norm(), 1e-15) << k[right].name;
    EXPECT_LT((tip(k[right]) - tip(k[left]).cwiseProduct(S)).norm(), 1e-15) << k[right].name;
    EXPECT_NEAR(k[right].rest_T.linear().determinant(), 1.0, 1e-12);
  }
  EXPECT_EQ(k[forearm_r].parent, bone(doc, "upper_arm_r"));  // the rig's parent, itself mirrored by name
  EXPECT_EQ(k[forearm_r].weight_index, before.skeleton[forearm_r].weight_index);  // the rig's weights stay
  EXPECT_EQ(k[forearm_r].xzx_min, Eigen::Vector3d(-40, -20, -60));
  EXPECT_EQ(k[forearm_r].xzx_max, Eigen::Vector3d(10, 50, 30));

  // Angles (a, b, c) on the left and (-a, b, -c) on the right pose mirror images.
  const kinema::Model model = kinema::document_model(doc);
  kinema::Skeleton posed = model.skeleton;
  for (const auto& [left, right, xzx] : {std::tuple{forearm, forearm_r, Eigen::Vector3d(25, 35, -15)},
                                         {hand, hand_r, Eigen::Vector3d(-30, 20, 10)},
                                         {finger, finger_r, Eigen::Vector3d(15, -40, 5)}}) {
    posed[left].xzx = xzx;
    posed[right].xzx = xzx.cwiseProduct(Eigen::Vector3d(-1, 1, -1));
  }
  const kinema::ModelPose pose = kinema::model_pose_of(model, posed);
  const Eigen::Vector3d left_tip = pose.T[finger] * tip(k[finger]), right_tip = pose.T[finger_r] * tip(k[finger_r]);
  EXPECT_GT((left_tip - tip(k[finger])).norm(), 0.05);
  EXPECT_LT((right_tip - left_tip.cwiseProduct(S)).norm(), 1e-12);

  // Symmetrising again changes nothing; only bones on the plane are refused.
  kinema::DocumentState once = doc.state;
  history.execute(doc.state, kinema::symmetrise_bones({forearm, hand, finger}));
  EXPECT_TRUE(doc.state == once);
  EXPECT_THROW(history.execute(doc.state, kinema::symmetrise_bones({bone(doc, "spine")})), kinema::Error);
  // Both sides of a pair chosen: the right goes onto the left, as in Blender.
  history.execute(doc.state, kinema::move_tip(forearm_r, tip(k[forearm_r]) + Eigen::Vector3d(0, 0.03, 0)));
  history.execute(doc.state, kinema::symmetrise_bones({forearm, forearm_r}));
  EXPECT_LT((tip(k[forearm]) - tip(k[forearm_r]).cwiseProduct(S)).norm(), 1e-15);
  EXPECT_LT((tip(k[forearm_r]) - tip(once.skeleton[forearm_r]) - Eigen::Vector3d(0, 0.03, 0)).norm(), 1e-15);
  for (int step = 0; step < 4; ++step) history.undo(doc.state);
  EXPECT_TRUE(doc.state == before);
}

TEST(SkeletonEditing, AGltfRigWhoseBonesHangUnderAnAddedOneOrARootPlaysItsClipAsBefore) {
  Document doc = kinema::open_document(kinema_test::source_path("assets/morph/blob.gltf"));
  History history;
  const int neck = bone(doc, "neck"), head = bone(doc, "head");
  const kinema::ModelPose was = kinema::model_pose_at(kinema::document_model(doc), 0, 0.3);
  const std::vector<kinema::Track> baked = kinema::bake_clip(doc, 0);
  const Eigen::Vector3d base = joint(doc.state.skeleton[neck]);
  history.execute(doc.state, kinema::add_bone(-1, base - Eigen::Vector3d(0, 0.2, 0), base, "collar"));
  history.execute(doc.state, kinema::reparent_bone(neck, 2));
  history.execute(doc.state, kinema::reparent_bone(head, -1));  // its parent's node is no longer its parent
  const kinema::ModelPose now = kinema::model_pose_at(kinema::document_model(doc), 0, 0.3);
  for (const int b : {neck, head}) EXPECT_LT((now.T[b].matrix() - was.T[b].matrix()).norm(), 1e-12) << b;
  EXPECT_LT((now.T[2].matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);  // collar: no motion of its own
  const std::vector<kinema::Track> rebaked = kinema::bake_clip(doc, 0);
  ASSERT_EQ(rebaked.size(), baked.size());
  for (std::size_t t = 0; t < baked.size(); ++t) {
    EXPECT_EQ(rebaked[t].bone, baked[t].bone);
    EXPECT_GE(rebaked[t].keys.size(), baked[t].keys.size());  // the head's times now include the neck's
  }
}

TEST(SkeletonEditing, AGltfRigWithADeletedBonePlaysItsClipAsTheFileMovesTheRestAndExportsRebuilt) {
  for (const std::string deleted : {"neck", "head"}) {
    Document doc = kinema::open_document(kinema_test::source_path("assets/morph/blob.gltf"));
    History history;
    const kinema::Model was_model = kinema::document_model(doc);
    const int gone = bone(doc, deleted), kept = 1 - gone;
    const std::string kept_name = doc.state.skeleton[kept].name;
    history.execute(doc.state, kinema::delete_bone(gone, doc.rig));
    ASSERT_EQ(doc.state.skeleton.size(), 1u);
    EXPECT_EQ(doc.state.skeleton[0].name, kept_name);
    const kinema::Model model = kinema::document_model(doc);
    ASSERT_TRUE(model.clips[0].transforms);
    ASSERT_EQ(model.clips[0].transforms->bone_node.size(), 1u);
    for (const double t : {0.0, 0.3, 0.7}) {
      // The bone that stays moves as the file moves it; every vertex follows it rigidly.
      const kinema::ModelPose was = kinema::model_pose_at(was_model, 0, t), now = kinema::model_pose_at(model, 0, t);
      EXPECT_LT((now.T[0].matrix() - was.T[kept].matrix()).norm(), 1e-12) << deleted << " " << t;
      Eigen::MatrixXd U, morphed, normals;
      kinema::posed_mesh(model, now, kinema::SkinningMethod::Lbs, U);
      kinema::morph_mesh(model.morphs, now.morphs, model.V, model.N, morphed, normals);
      const Eigen::MatrixXd rigid = (morphed * now.T[0].linear().transpose()).rowwise() + now.T[0].translation().transpose();
      EXPECT_LT((U - rigid).cwiseAbs().maxCoeff(), 1e-6 * kinema::bounding_box_diagonal(model.V)) << deleted << " " << t;
    }
    const std::vector<kinema::Track> baked = kinema::bake_clip(doc, 0);
    for (const kinema::Track& t : baked) EXPECT_EQ(t.bone, 0);
    const std::string out = kinema_test::scratch_dir("skeleton_deleted_gltf") + "/" + deleted + ".glb";
    kinema::export_gltf(model, {0}, 30.0, out, kinema::gltf_export_source(model, doc.rig->path));
    const kinema::Model back = kinema::load_model(out);
    ASSERT_EQ(back.skeleton.size(), 1u);
    EXPECT_EQ(back.skeleton[0].name, kept_name);
    const kinema::ModelPose exported = kinema::model_pose_at(back, 0, 0.3), here = kinema::model_pose_at(model, 0, 0.3);
    Eigen::MatrixXd U_back, U_here;
    kinema::posed_mesh(back, exported, kinema::SkinningMethod::Lbs, U_back);
    kinema::posed_mesh(model, here, kinema::SkinningMethod::Lbs, U_here);
    EXPECT_LT((U_back - U_here).cwiseAbs().maxCoeff(), 1e-5 * kinema::bounding_box_diagonal(model.V)) << deleted;
  }
}

TEST(SkeletonEditing, AGltfRigWithAnAddedBonePlaysItsClipAndExportsRebuilt) {
  Document doc = kinema::open_document(kinema_test::source_path("assets/morph/blob.gltf"));
  History history;
  const int head = bone(doc, "head");
  const Eigen::Vector3d top = tip(doc.state.skeleton[head]);
  history.execute(doc.state, kinema::add_bone(head, top, top + Eigen::Vector3d(0, 0.2, 0), "antenna"));
  const kinema::Model model = kinema::document_model(doc);
  ASSERT_FALSE(model.clips.empty());
  ASSERT_TRUE(model.clips[0].transforms);
  const kinema::ModelPose pose = kinema::model_pose_at(model, 0, 0.3);
  ASSERT_EQ(pose.T.size(), model.skeleton.size());
  // The antenna follows the head: it has no motion of its own.
  EXPECT_LT((pose.T.back().matrix() - pose.T[head].matrix()).norm(), 1e-12);
  EXPECT_EQ(kinema::gltf_export_source(model, doc.rig->path), "");
  const std::string out = kinema_test::scratch_dir("skeleton_editing_gltf") + "/antenna.glb";
  std::vector<int> clips(model.clips.size());
  for (std::size_t k = 0; k < clips.size(); ++k) clips[k] = static_cast<int>(k);
  kinema::export_gltf(model, clips, 30.0, out, kinema::gltf_export_source(model, doc.rig->path));
  const kinema::Model back = kinema::load_model(out);
  ASSERT_EQ(back.skeleton.size(), model.skeleton.size());
  EXPECT_EQ(back.skeleton.back().name, "antenna");
}

}  // namespace

// Every command on a Kinema document (.kinema) as on a rig: the saved pose
// without --time, the document's clips by index or name, its limits and its
// pose for ik; and a document whose rig is missing or changed, or that is
// malformed, gets an error naming the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "obj_file.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/transformed_tips.h"
#include "test_assets.h"

using kinema_test::run_kinema;
using namespace kinema;

namespace {

// A robot-arm document beside copies of the rig's files: bone 3 bent by
// hand (an override of its track), bone 4's bend limited to ±5° (the rig
// allows ±60°), a second clip "reach" with linear keys on bone 4, the
// playhead at 1.25 s, one IK target.
std::string make_document_file(const std::string& dir) {
  for (const char* ext : {".json", ".ply", ".dmat"})
    std::filesystem::copy_file(kinema_test::shared_asset(std::string("course/robot-arm") + ext), dir + "/robot-arm" + ext);
  Document doc = open_document(dir + "/robot-arm.json");
  doc.state.skeleton[3].xzx = Eigen::Vector3d(0, 35, 0);
  doc.state.posed[3] = 1;
  doc.state.skeleton[4].xzx_min[1] = -5;
  doc.state.skeleton[4].xzx_max[1] = 5;
  for (Track& track : doc.state.clip().tracks)  // as the editor's set_limits clamps them
    if (track.bone == 4)
      for (Keyframe& key : track.keys) key.second[1] = std::clamp(key.second[1], -5.0, 5.0);
  Track reach;
  reach.bone = 4;
  reach.interpolation = Interpolation::Linear;
  reach.keys = {{0.0, Eigen::Vector3d(0, -5, 0)}, {2.0, Eigen::Vector3d(0, 5, 0)}};
  doc.state.clips.push_back({"reach", 2.0, {reach}, -1, {}, {}});
  doc.state.targets.push_back({6, Eigen::Vector3d(0.1, 0.2, 0.3), false});
  doc.time = 1.25;
  save_document(doc, dir + "/arm.kinema");
  return dir + "/arm.kinema";
}


Eigen::MatrixXd lbs(const Model& model, const Skeleton& posed, const Transforms& T) {
  Eigen::MatrixXd U;
  linear_blend_skinning(model.V, posed, T, model.W, U);
  return U;
}

}  // namespace

TEST(DocumentCli, InfoReportsTheRigTheClipsTheLimitsAndTheTargets) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string doc = make_document_file(kinema_test::scratch_dir("document_cli_info"));
  const auto result = run_kinema("info " + doc + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json info = nlohmann::json::parse(result.output);
  EXPECT_NE(info["document"]["rig"].get<std::string>().find("robot-arm.json"), std::string::npos);
  EXPECT_EQ(info["document"]["current_clip"], 0);
  ASSERT_EQ(info["clips"].size(), 2u);
  EXPECT_EQ(info["clips"][1]["name"], "reach");
  EXPECT_EQ(info["clips"][1]["duration"], 2.0);
  EXPECT_EQ(info["bones"][4]["xzx_max"][1], 5.0);
  ASSERT_EQ(info["ik_targets"].size(), 1u);
  EXPECT_EQ(info["ik_targets"][0]["bone"], 6);
  EXPECT_EQ(info["ik_effectors"], nlohmann::json::array({6}));
}

TEST(DocumentCli, PoseWithoutTimeIsThePoseTheEditorShowed) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_pose_saved");
  const std::string doc = make_document_file(dir);
  const auto result = run_kinema("pose " + doc + " --out " + dir + "/saved.obj");
  ASSERT_EQ(result.status, 0) << result.output;
  const Document opened = open_document(doc);
  Skeleton shown;
  Transforms T;
  shown_pose(opened, shown, T);
  EXPECT_EQ(shown[3].xzx, Eigen::Vector3d(0, 35, 0)) << "the hand pose overrides bone 3's track";
  const Eigen::MatrixXd expected = lbs(*opened.rig, shown, T);
  EXPECT_LT((kinema_test::obj_vertices(dir + "/saved.obj") - expected).cwiseAbs().maxCoeff(), 1e-12);
  // --time samples the clip instead: bone 2 follows its track again.
  ASSERT_EQ(run_kinema("pose " + doc + " --time 1.25 --out " + dir + "/sampled.obj").status, 0);
  EXPECT_GT((kinema_test::obj_vertices(dir + "/sampled.obj") - expected).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(DocumentCli, PoseAndTipsSampleAClipChosenByNameOrIndex) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_pose_clip");
  const std::string doc = make_document_file(dir);
  const Model model = document_model(open_document(doc));
  Skeleton posed;
  Transforms T;
  pose_at(model, 1, 0.5, posed, T);
  EXPECT_EQ(posed[4].xzx, Eigen::Vector3d(0, -2.5, 0));
  for (const char* clip : {"reach", "1"}) {
    ASSERT_EQ(run_kinema("pose " + doc + " --clip " + clip + " --time 0.5 --out " + dir + "/p.obj").status, 0);
    EXPECT_LT((kinema_test::obj_vertices(dir + "/p.obj") - lbs(model, posed, T)).cwiseAbs().maxCoeff(), 1e-12) << clip;
  }
  const auto tips = run_kinema("tips " + doc + " --clip reach --time 0.5");
  ASSERT_EQ(tips.status, 0) << tips.output;
  const nlohmann::json list = nlohmann::json::parse(tips.output);
  const Eigen::Vector3d tip = T[6] * rest_tip(posed[6]);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(list[6][c].get<double>(), tip[c], 1e-12);
  const auto missing = run_kinema("pose " + doc + " --clip 5 --out " + dir + "/never.obj");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("no such clip (the file has 2)"), std::string::npos) << missing.output;
}

TEST(DocumentCli, IkStartsFromTheDocumentsPoseAndKeepsItsLimits) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_ik");
  const std::string doc = make_document_file(dir);
  // A goal far out of reach pulls every joint to its limit.
  const auto result = run_kinema("ik " + doc + " --target 6=40,40,40 --out " + dir + "/r.json");
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json r = nlohmann::json::parse(kinema::read_file(dir + "/r.json"));
  EXPECT_LE(std::abs(r["angles"][4][1].get<double>()), 5.0) << "the document limits bone 4's bend to ±5°";
  // A goal where the saved pose already puts the tip: the solve ends where it started.
  Skeleton shown;
  Transforms T;
  shown_pose(open_document(doc), shown, T);
  const Eigen::Vector3d tip = T[6] * rest_tip(shown[6]);
  std::ostringstream goal;
  goal.precision(17);
  goal << "6=" << tip.x() << "," << tip.y() << "," << tip.z();
  const auto start = run_kinema("ik " + doc + " --target " + goal.str() + " --out " + dir + "/s.json");
  ASSERT_EQ(start.status, 0) << start.output;
  const nlohmann::json s = nlohmann::json::parse(kinema::read_file(dir + "/s.json"));
  for (int b = 0; b < 7; ++b)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s["angles"][b][a].get<double>(), shown[b].xzx[a], 1e-9) << "bone " << b;
  EXPECT_NE(shown[5].xzx, Eigen::Vector3d::Zero()) << "the saved pose is not the rest pose";
}

TEST(DocumentCli, RenderDrawsAFrameAndTheClipsFrames) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_render");
  const std::string doc = make_document_file(dir);
  const auto frame = run_kinema("render " + doc + " --size 96x64 --out " + dir + "/f.png");
  ASSERT_EQ(frame.status, 0) << frame.output;
  EXPECT_TRUE(std::filesystem::file_size(dir + "/f.png") > 0);
  const auto frames = run_kinema("render " + doc + " --clip reach --frames 3 --size 96x64 --out " + dir + "/frames/");
  ASSERT_EQ(frames.status, 0) << frames.output;
  for (const char* name : {"frame_0000.png", "frame_0001.png", "frame_0002.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/frames/" + name)) << name;
  EXPECT_NE(kinema_test::file_text(dir + "/frames/frame_0000.png"), kinema_test::file_text(dir + "/frames/frame_0002.png"));
}

TEST(DocumentCli, ExportWritesTheChosenClipUnderItsName) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_export");
  const std::string doc = make_document_file(dir);
  const auto one = run_kinema("export " + doc + " --clip reach --out " + dir + "/reach.gltf");
  ASSERT_EQ(one.status, 0) << one.output;
  const Model reach = load_gltf(dir + "/reach.gltf");
  ASSERT_EQ(reach.clips.size(), 1u);
  EXPECT_EQ(reach.clips[0].name, "reach");
  ASSERT_EQ(run_kinema("export " + doc + " --out " + dir + "/all.glb").status, 0);
  EXPECT_EQ(load_gltf(dir + "/all.glb").clips.size(), 2u);
}

TEST(DocumentCli, AMissingRigIsAnErrorNamingBothFiles) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_missing_rig");
  const std::string doc = make_document_file(dir);
  std::filesystem::remove(dir + "/robot-arm.json");
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"info", ""}, {"tips", ""}, {"pose", " --out " + dir + "/never"}, {"export", " --out " + dir + "/never.glb"}};
  for (const auto& [command, output] : commands) {
    const auto result = run_kinema(command + " " + doc + output);
    EXPECT_EQ(result.status, 1) << command << ": " << result.output;
    EXPECT_NE(result.output.find("kinema: error: " + doc + ": rig: the rig " + dir + "/robot-arm.json does not exist"),
              std::string::npos)
        << result.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/never"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/never.glb"));
}

TEST(DocumentCli, ARigWhoseBonesChangedIsAnErrorNamingBothFiles) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_changed_rig");
  const std::string doc = make_document_file(dir);
  // One bone fewer: the rig was edited after the document was saved.
  nlohmann::json json = nlohmann::json::parse(kinema::read_file(dir + "/robot-arm.json"));
  json["bones"].erase(json["bones"].size() - 1);
  json["fk_animation"] = nlohmann::json::array();
  write_file_atomically(dir + "/robot-arm.json", json.dump());
  const auto result = run_kinema("pose " + doc + " --out " + dir + "/never.obj");
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("kinema: error: " + doc + ": bones: "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(dir + "/robot-arm.json has 6"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/never.obj"));
}

TEST(DocumentCli, AMalformedDocumentIsAnErrorNamingThePlace) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("document_cli_malformed");
  const std::string doc = make_document_file(dir);
  const std::string good = kinema::read_file(doc);
  write_file_atomically(doc, good.substr(0, good.size() / 2));
  auto result = run_kinema("info " + doc);
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: " + doc + ": byte "), std::string::npos) << result.output;
  std::string text = good;
  const std::string from = "\"clip\": 0";
  write_file_atomically(doc, text.replace(text.find(from), from.size(), "\"clip\": 7"));
  result = run_kinema("pose " + doc + " --out " + dir + "/never.obj");
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: " + doc + ": clip: must be the index of one of the document's clips"),
            std::string::npos)
      << result.output;
}

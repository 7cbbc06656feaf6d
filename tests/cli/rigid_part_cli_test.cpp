// Every command on glTF rigs with rigid parts (gltf_rigid_rigs.h): the real
// binary on files written here, checked against node transforms composed by hand.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "engine/gltf_rigid_rigs.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;
using namespace gltf_test;

namespace {

// Writes the rig into a fresh scratch folder; outputs go beside it (folder_of).
std::string written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("rigid_cli_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return path;
}

std::string folder_of(const std::string& path) { return std::filesystem::path(path).parent_path().string(); }

std::vector<Eigen::Vector3d> obj_vertices(const std::string& path) {
  std::vector<Eigen::Vector3d> vertices;
  std::stringstream in(kinema_test::file_text(path));
  std::string line;
  while (std::getline(in, line)) {
    double x, y, z;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) vertices.emplace_back(x, y, z);
  }
  return vertices;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance, const std::string& what) {
  EXPECT_LT((actual - expected).norm(), tolerance) << what << ": " << actual.transpose() << " vs " << expected.transpose();
}

}  // namespace

TEST(RigidPartCli, InfoListsThePartsAsBones) {
  const auto result = run_kinema("info " + quoted(written(mechanical_rig(), "info")) + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto info = nlohmann::json::parse(result.output);
  ASSERT_EQ(info["bones"].size(), 3u);
  EXPECT_EQ(info["bones"][1]["name"], "arm");
  EXPECT_EQ(info["bones"][1]["parent"], 0);
  ASSERT_EQ(info["rigid_parts"].size(), 3u);
  EXPECT_EQ(info["rigid_parts"][2]["bone"], 2);
  EXPECT_EQ(info["rigid_parts"][2]["vertices"], 3);
  const auto text = run_kinema("info " + quoted(written(character_with_prop(), "info_text")));
  EXPECT_NE(text.output.find("rigid parts: 1\n  bone 2  sword  3 vertices, 1 faces"), std::string::npos) << text.output;
}

TEST(RigidPartCli, PoseWritesEachPartWhereItsNodeIs) {
  const std::string rig = written(mechanical_rig(), "pose");
  const std::string out = folder_of(rig) + "/posed.obj";
  const auto result = run_kinema("pose " + quoted(rig) + " --time 0.5 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const auto v = obj_vertices(out);
  ASSERT_EQ(v.size(), 9u);
  const MechanicalPose pose = mechanical_pose(0.5);
  for (int k = 0; k < 3; ++k) {
    expect_near(v[k], pose.base * triangle()[k], 1e-9, "base");
    expect_near(v[3 + k], pose.arm * triangle()[k], 1e-9, "arm");
    expect_near(v[6 + k], pose.wheel * triangle()[k], 1e-9, "wheel");
  }
}

TEST(RigidPartCli, PoseOnTheGpuMatchesTheCpuForAPropInAHand) {
  setenv("KINEMA_VALIDATION", "1", 1);
  const std::string rig = written(character_with_prop(), "pose_gpu");
  const std::string dir = folder_of(rig);
  ASSERT_EQ(run_kinema("pose " + quoted(rig) + " --time 0.75 --out " + quoted(dir + "/cpu.obj")).status, 0);
  const auto result = run_kinema("pose " + quoted(rig) + " --time 0.75 --gpu --out " + quoted(dir + "/gpu.obj"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output.find("kinema: vulkan "), std::string::npos) << "validation: " << result.output;
  const auto cpu = obj_vertices(dir + "/cpu.obj"), gpu = obj_vertices(dir + "/gpu.obj");
  ASSERT_EQ(cpu.size(), 9u);
  ASSERT_EQ(gpu.size(), cpu.size());
  for (std::size_t j = 0; j < cpu.size(); ++j) expect_near(gpu[j], cpu[j], 1e-6, "vertex " + std::to_string(j));
  for (int k = 0; k < 3; ++k) expect_near(cpu[6 + k], sword_pose(0.75) * triangle()[k], 1e-9, "sword");
}

TEST(RigidPartCli, TipsOfAPartFollowItsNode) {
  const auto result = run_kinema("tips " + quoted(written(mechanical_rig(), "tips")) + " --time 0.5");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto tips = nlohmann::json::parse(result.output);
  ASSERT_EQ(tips.size(), 3u);
  // The arm's tip at rest is its origin (1, 3, 0) plus its length 3 along +y; it moves by G(t) · G(0)⁻¹.
  const Eigen::Vector3d expected = mechanical_pose(0.5).arm * mechanical_pose(0.0).arm.inverse() * Eigen::Vector3d(1, 6, 0);
  expect_near(Eigen::Vector3d(tips[1][0], tips[1][1], tips[1][2]), expected, 1e-9, "arm tip");
}

TEST(RigidPartCli, IkMovesTheArmTipToATarget) {
  const std::string rig = written(mechanical_rig(), "ik");
  const std::string out = folder_of(rig) + "/ik.json";
  // The arm's tip at rest is (1, 6, 0); bending the base a quarter turn about x brings it to (1, 0, 6).
  const auto result = run_kinema("ik " + quoted(rig) + " --target arm=1,0,6 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const auto solved = nlohmann::json::parse(kinema_test::file_text(out));
  EXPECT_TRUE(solved["converged"].get<bool>()) << solved.dump();
  expect_near(Eigen::Vector3d(solved["tips"][0][0], solved["tips"][0][1], solved["tips"][0][2]), Eigen::Vector3d(1, 0, 6),
              1e-4, "arm tip");
}

TEST(RigidPartCli, RenderDrawsARigidRigWithValidationClean) {
  setenv("KINEMA_VALIDATION", "1", 1);
  const std::string rig = written(mechanical_rig(), "render"), out = folder_of(rig) + "/mechanical.png";
  const auto result = run_kinema("render " + quoted(rig) + " --time 0.5 --size 96x64 --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output.find("kinema: vulkan "), std::string::npos) << "validation: " << result.output;
  EXPECT_EQ(kinema_test::file_text(out).substr(1, 3), "PNG");
}

TEST(RigidPartCli, ExportWritesThePartsBackAsMovingNodes) {
  const std::string rig = written(character_with_prop(), "export");
  const std::string out = folder_of(rig) + "/prop.glb";
  ASSERT_EQ(run_kinema("export " + quoted(rig) + " --out " + quoted(out)).status, 0);
  const auto info = run_kinema("info " + quoted(out) + " --json");
  ASSERT_EQ(info.status, 0) << info.output;
  const auto parsed = nlohmann::json::parse(info.output);
  ASSERT_EQ(parsed["rigid_parts"].size(), 1u);
  EXPECT_EQ(parsed["rigid_parts"][0]["bone"], 2);
  // The export keeps the file's nodes, so the re-import lists the vertices
  // in the source's order and poses each where the source does.
  const std::string posed = folder_of(rig) + "/posed.obj", source_posed = folder_of(rig) + "/source_posed.obj";
  ASSERT_EQ(run_kinema("pose " + quoted(out) + " --time 1 --out " + quoted(posed)).status, 0);
  ASSERT_EQ(run_kinema("pose " + quoted(rig) + " --time 1 --out " + quoted(source_posed)).status, 0);
  const auto v = obj_vertices(posed), expected = obj_vertices(source_posed);
  ASSERT_EQ(v.size(), 9u);
  ASSERT_EQ(expected.size(), 9u);
  for (std::size_t k = 0; k < v.size(); ++k) expect_near(v[k], expected[k], 1e-6, "vertex " + std::to_string(k));
}

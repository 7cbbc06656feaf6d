// The kinema command line as a user runs it: real binary, real files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {


std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.compare(0, prefix.size(), prefix) == 0) lines.push_back(line);
  return lines;
}

}  // namespace

TEST(Cli, OverviewListsEverySubcommand) {
  const auto result = run_kinema("--help");
  EXPECT_EQ(result.status, 0);
  for (const char* name : {"info", "pose", "tips", "ik"}) EXPECT_NE(result.output.find(name), std::string::npos) << name;
}

TEST(Cli, VersionIsTheCMakeProjects) {
  const auto result = run_kinema("--version");
  EXPECT_EQ(result.status, 0);
  EXPECT_EQ(result.output, std::string("kinema ") + KINEMA_PROJECT_VERSION + "\n");
}

TEST(Cli, NoArgumentsIsAUsageError) { EXPECT_EQ(run_kinema("").status, 2); }

TEST(Cli, UnknownCommandIsAUsageError) {
  const auto result = run_kinema("frobnicate");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("kinema: error: unknown command \"frobnicate\""), std::string::npos);
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* name : {"info", "pose", "tips", "ik"}) {
    const auto result = run_kinema(std::string(name) + " --help");
    EXPECT_EQ(result.status, 0) << name;
    EXPECT_NE(result.output.find(std::string("usage: kinema ") + name), std::string::npos) << name;
  }
}

TEST(Cli, IkHelpNamesEverySolver) {
  const auto result = run_kinema("ik --help");
  for (const auto& name : kinema::kIkSolverNames) EXPECT_NE(result.output.find(name), std::string::npos) << name;
}

TEST(Cli, UnknownOptionIsAUsageError) {
  const auto result = run_kinema("info x.json --frobnicate");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("unknown option --frobnicate"), std::string::npos);
}

TEST(Cli, MissingFileIsAnErrorNamingIt) {
  const auto result = run_kinema("info /nonexistent/rig.json");
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: /nonexistent/rig.json"), std::string::npos) << result.output;
}

TEST(Cli, InfoReportsTheRobotArm) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const auto result = run_kinema("info " + quoted(rig) + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto info = nlohmann::json::parse(result.output);
  EXPECT_EQ(info["format"], "course");
  EXPECT_EQ(info["bones"].size(), 7u);
  EXPECT_EQ(info["vertices"], 4646);
  EXPECT_EQ(info["faces"], 9268);
  EXPECT_EQ(info["bones"][3]["parent"], 2);
  EXPECT_DOUBLE_EQ(info["bones"][3]["xzx_min"][1].get<double>(), -60.0);
  ASSERT_EQ(info["clips"].size(), 1u);
  EXPECT_DOUBLE_EQ(info["clips"][0]["duration"].get<double>(), 6.0);
  EXPECT_EQ(info["ik_effectors"], nlohmann::json::array({6}));
}

TEST(Cli, InfoTextNamesCounts) {
  REQUIRE_SHARED_ASSET(rig, "course/ikea-lamp.json");
  const auto result = run_kinema("info " + quoted(rig));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("bones: 5"), std::string::npos);
  EXPECT_NE(result.output.find("vertices: 12440"), std::string::npos);
  EXPECT_NE(result.output.find("ik effectors: 4"), std::string::npos);
}

TEST(Cli, PoseAtTimeZeroIsTheRestMeshInPlyOrder) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string out = kinema_test::scratch_dir("cli_pose_rest") + "/rest.obj";
  const auto result = run_kinema("pose " + quoted(rig) + " --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const std::string obj = kinema_test::file_text(out);
  const auto v = lines_starting(obj, "v ");
  const auto f = lines_starting(obj, "f ");
  ASSERT_EQ(v.size(), 4646u);
  ASSERT_EQ(f.size(), 9268u);
  // Every key of robot-arm at t = 0 is (0, 0, 0), so the pose is the rest mesh.
  const kinema::Model model = kinema::load_model(rig);
  for (size_t j = 0; j < v.size(); j += 97) {
    double x, y, z;
    ASSERT_EQ(std::sscanf(v[j].c_str(), "v %lf %lf %lf", &x, &y, &z), 3);
    EXPECT_NEAR(x, model.V(j, 0), 1e-12);
    EXPECT_NEAR(y, model.V(j, 1), 1e-12);
    EXPECT_NEAR(z, model.V(j, 2), 1e-12);
  }
  int a, b, c;
  ASSERT_EQ(std::sscanf(f[0].c_str(), "f %d %d %d", &a, &b, &c), 3);
  EXPECT_EQ(a, model.F(0, 0) + 1);
}

TEST(Cli, PoseWithoutOutIsAUsageError) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const auto result = run_kinema("pose " + quoted(rig));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("--out is required"), std::string::npos);
}

TEST(Cli, AnglesCannotBeCombinedWithTime) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const auto result = run_kinema("tips " + quoted(rig) + " --angles a.json --time 1");
  EXPECT_EQ(result.status, 2);
}

TEST(Cli, AnglesFileWithWrongBoneCountIsRejected) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string angles = kinema_test::scratch_dir("cli_angles_count") + "/a.json";
  std::ofstream(angles) << R"({"angles": [[0,0,0],[0,0,0]]})";
  const auto result = run_kinema("tips " + quoted(rig) + " --angles " + quoted(angles));
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("has 2 entries, the rig has 7 bones"), std::string::npos) << result.output;
}

TEST(Cli, FailedPoseLeavesAnExistingOutputUntouched) {
  const std::string dir = kinema_test::scratch_dir("cli_pose_atomic");
  const std::string out = dir + "/keep.obj";
  std::ofstream(out) << "precious";
  std::ofstream(dir + "/bad.json") << "{ not json";
  const auto result = run_kinema("pose " + quoted(dir + "/bad.json") + " --out " + quoted(out));
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(kinema_test::file_text(out), "precious");
}

TEST(Cli, TipsOfATwistedBaseFollowTheAnimation) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const auto result = run_kinema("tips " + quoted(rig) + " --time 0");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto tips = nlohmann::json::parse(result.output);
  ASSERT_EQ(tips.size(), 7u);
  // Bone 1: rest_T rotates +x onto +y, length 0.04142, so its rest tip is (0, 0.04142, 0).
  EXPECT_NEAR(tips[1][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(tips[1][1].get<double>(), 0.04142, 1e-12);
  EXPECT_NEAR(tips[1][2].get<double>(), 0.0, 1e-12);
}

TEST(Cli, IkMovesTheTipOntoAReachableTarget) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  // A target made by the clip itself: the last tip at t = 1 s is reachable.
  const auto at_one = run_kinema("tips " + quoted(rig) + " --time 1");
  ASSERT_EQ(at_one.status, 0) << at_one.output;
  const auto tip = nlohmann::json::parse(at_one.output)[6];
  char target[256];
  std::snprintf(target, sizeof target, "6=%.17g,%.17g,%.17g", tip[0].get<double>(), tip[1].get<double>(),
                tip[2].get<double>());
  const std::string out = kinema_test::scratch_dir("cli_ik") + "/r.json";
  const auto result = run_kinema("ik " + quoted(rig) + " --target " + target + " --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const auto r = nlohmann::json::parse(kinema_test::file_text(out));
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_EQ(r["angles"].size(), 7u);
  ASSERT_EQ(r["tips"].size(), 1u);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(r["tips"][0][d].get<double>(), tip[d].get<double>(), 1e-4);
  for (const char* field : {"objective", "iterations", "seconds"}) EXPECT_TRUE(r.contains(field)) << field;
}

TEST(Cli, IkRejectsAnUnknownBone) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const auto result = run_kinema("ik " + quoted(rig) + " --target hand=0,0,0 --out /tmp/never.json");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("no bone named or numbered \"hand\""), std::string::npos) << result.output;
}

namespace {

// The tip and frame (T_b · rest_T_b, as w,x,y,z) of robot-arm's last bone at
// admissible angles, by forward kinematics: a 6-DoF goal the arm reaches.
struct FrameGoal {
  std::string position, orientation;
};

FrameGoal robot_arm_goal(const std::string& rig) {
  kinema::Model model = kinema::load_model(rig);
  model.skeleton[2].xzx = Eigen::Vector3d(70, 0, 0);
  model.skeleton[3].xzx = Eigen::Vector3d(0, 30, 0);
  model.skeleton[4].xzx = Eigen::Vector3d(0, -45, 0);
  model.skeleton[5].xzx = Eigen::Vector3d(0, 20, 0);
  model.skeleton[6].xzx = Eigen::Vector3d(0, 0, 100);
  kinema::Transforms T;
  kinema::forward_kinematics(model.skeleton, T);
  const Eigen::Affine3d frame = T[6] * model.skeleton[6].rest_T;
  const Eigen::Vector3d tip = frame * Eigen::Vector3d(model.skeleton[6].length, 0, 0);
  const Eigen::Quaterniond q(frame.linear());
  char position[256], orientation[256];
  std::snprintf(position, sizeof position, "%.17g,%.17g,%.17g", tip.x(), tip.y(), tip.z());
  std::snprintf(orientation, sizeof orientation, "%.17g,%.17g,%.17g,%.17g", q.w(), q.x(), q.y(), q.z());
  return {position, orientation};
}

nlohmann::json run_ik_json(const std::string& arguments, const std::string& scratch) {
  const std::string out = kinema_test::scratch_dir(scratch) + "/r.json";
  const auto result = run_kinema("ik " + arguments + " --out " + quoted(out));
  EXPECT_EQ(result.status, 0) << result.output;
  if (result.status != 0) return nlohmann::json();
  return nlohmann::json::parse(kinema_test::file_text(out));
}

}  // namespace

TEST(Cli, IkTurnsTheEffectorFrameToAnOrientation) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const FrameGoal goal = robot_arm_goal(rig);
  const auto r = run_ik_json(quoted(rig) + " --target 6=" + goal.position + " --orient 6=" + goal.orientation,
                             "cli_ik_orient");
  ASSERT_TRUE(r.is_object());
  EXPECT_TRUE(r["converged"].get<bool>());
  ASSERT_EQ(r["effectors"].size(), 1u);
  EXPECT_EQ(r["effectors"][0]["bone"], 6);
  // robot-arm's bones add up to about 0.74 model units.
  EXPECT_LT(r["effectors"][0]["position_error"].get<double>(), 1e-6);
  EXPECT_LT(r["effectors"][0]["orientation_error_deg"].get<double>(), 0.01);
}

TEST(Cli, IkGivesANullOrientationErrorWithoutOrient) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const FrameGoal goal = robot_arm_goal(rig);
  const auto r = run_ik_json(quoted(rig) + " --target 6=" + goal.position, "cli_ik_no_orient");
  ASSERT_TRUE(r.is_object());
  ASSERT_EQ(r["effectors"].size(), 1u);
  EXPECT_TRUE(r["effectors"][0]["orientation_error_deg"].is_null());
  EXPECT_LT(r["effectors"][0]["position_error"].get<double>(), 1e-6);
}

TEST(Cli, IkChainLeavesTheBonesAboveItAtRest) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const FrameGoal goal = robot_arm_goal(rig);
  const auto r = run_ik_json(quoted(rig) + " --target 6=" + goal.position + " --chain 6=2", "cli_ik_chain");
  ASSERT_TRUE(r.is_object());
  for (int bone = 0; bone < 5; ++bone)
    EXPECT_EQ(r["angles"][bone], nlohmann::json::array({0.0, 0.0, 0.0})) << "bone " << bone;
}

TEST(Cli, IkTakesAPoleAndWeights) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const FrameGoal goal = robot_arm_goal(rig);
  const auto r = run_ik_json(quoted(rig) + " --target 6=" + goal.position + " --orient 6=" + goal.orientation +
                                 " --pole 6=0.5,0.5,0 --weight 6=1,0.5",
                             "cli_ik_pole_weight");
  ASSERT_TRUE(r.is_object());
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_LT(r["effectors"][0]["orientation_error_deg"].get<double>(), 0.01);
}

TEST(Cli, IkRejectsBadGoalOptions) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string base = "ik " + quoted(rig) + " --target 6=0.1,0.2,0.3 --out /tmp/never.json ";
  const std::pair<const char*, const char*> cases[] = {
      {"--orient 6=1,1,0,0", "not a unit quaternion"},
      {"--orient 6=1,0,0", "--orient expects BONE=w,x,y,z"},
      {"--orient 3=1,0,0,0", "the bone has no --target"},
      {"--orient 6=1,0,0,0 --orient 6=0,1,0,0", "given twice"},
      {"--pole 6=1,nan,0", "--pole expects BONE=x,y,z with finite numbers"},
      {"--chain 6=1.5", "--chain expects BONE=N with a whole number"},
      {"--chain 6=9", "bones up to its root"},
      {"--chain 6=1 --pole 6=0,1,0", "no middle joint"},
      {"--weight 6=-1", "must be finite and non-negative"},
      {"--weight 6=1,2,3", "--weight expects BONE=P[,R]"},
      {"--orient 6=1,0,0,0 --solver pgd", "solves tip positions only"},
  };
  for (const auto& [options, message] : cases) {
    const auto result = run_kinema(base + options);
    EXPECT_EQ(result.status, 2) << options;
    EXPECT_NE(result.output.find(message), std::string::npos) << options << ": " << result.output;
  }
}

TEST(Cli, RenderRejectsAMalformedSize) {
  for (const char* size : {"800", "800x", "x600", "80a0x600", "800x600x2", "-1x600"}) {
    const auto result = run_kinema(std::string("render any.json --size ") + size + " --out /tmp/never.png");
    EXPECT_EQ(result.status, 2) << size;
    EXPECT_NE(result.output.find("--size expects WxH"), std::string::npos) << size << ": " << result.output;
  }
}

TEST(Cli, RenderRejectsASizeOutOfRange) {
  const auto result = run_kinema("render any.json --size 0x600 --out /tmp/never.png");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("each side must be 1..8192 pixels"), std::string::npos) << result.output;
}

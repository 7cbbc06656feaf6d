// `kinema pose --gpu` end to end: the Vulkan compute result equals the CPU
// pose, the device is named, and with no usable device it fails, writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "cli_run.h"
#include "obj_file.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

TEST(PoseGpuCli, MatchesTheCpuPoseAndNamesTheDevice) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  setenv("KINEMA_VALIDATION", "1", 1);
  const std::string dir = kinema_test::scratch_dir("pose_gpu_cli");
  for (const char* method : {"lbs", "dqs"}) {
    const std::string cpu = dir + "/cpu_" + method + ".obj", gpu = dir + "/gpu_" + method + ".obj";
    const std::string common = "pose " + quoted(rig) + " --time 2.25 --skinning " + method;
    ASSERT_EQ(run_kinema(common + " --out " + quoted(cpu)).status, 0);
    const auto result = run_kinema(common + " --gpu --out " + quoted(gpu));
    ASSERT_EQ(result.status, 0) << result.output;
    EXPECT_NE(result.output.find("kinema: skinning on "), std::string::npos) << result.output;
    EXPECT_EQ(result.output.find("kinema: vulkan "), std::string::npos) << "validation: " << result.output;
    const Eigen::MatrixXd expected = kinema_test::obj_vertices(cpu), actual = kinema_test::obj_vertices(gpu);
    ASSERT_EQ(expected.rows(), 4646);
    ASSERT_EQ(actual.rows(), expected.rows());
    const double diagonal = (expected.colwise().maxCoeff() - expected.colwise().minCoeff()).norm();
    const double worst = (expected - actual).cwiseAbs().maxCoeff();
    EXPECT_LE(worst, 1e-5 * diagonal) << method;
  }
}

TEST(PoseGpuCli, FailsWithoutAUsableDeviceAndWritesNothing) {
  REQUIRE_SHARED_ASSET(rig, "course/robot-arm.json");
  const std::string out = kinema_test::scratch_dir("pose_gpu_cli_nodevice") + "/never.obj";
  setenv("KINEMA_DEVICE", "no-such-device-name", 1);
  const auto refused = run_kinema("pose " + quoted(rig) + " --gpu --out " + quoted(out));
  unsetenv("KINEMA_DEVICE");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("kinema: error: "), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("no-such-device-name"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

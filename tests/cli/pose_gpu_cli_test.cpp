// `kinema pose --gpu` end to end: the Vulkan compute result equals the CPU
// pose, the device is named, and with no usable device it fails, writing nothing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "cli_run.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

std::vector<std::array<double, 3>> obj_vertices(const std::string& path) {
  std::vector<std::array<double, 3>> vertices;
  std::stringstream in(kinema_test::file_text(path));
  std::string line;
  while (std::getline(in, line)) {
    std::array<double, 3> v;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &v[0], &v[1], &v[2]) == 3) vertices.push_back(v);
  }
  return vertices;
}

}  // namespace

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
    const auto expected = obj_vertices(cpu), actual = obj_vertices(gpu);
    ASSERT_EQ(expected.size(), 4646u);
    ASSERT_EQ(actual.size(), expected.size());
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& v : expected)
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], v[d]), hi[d] = std::max(hi[d], v[d]);
    const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    double worst = 0.0;
    for (size_t j = 0; j < expected.size(); ++j)
      for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(expected[j][d] - actual[j][d]));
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

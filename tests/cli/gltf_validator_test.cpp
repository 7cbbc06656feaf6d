// The Khronos glTF-Validator on what Kinema exports: every shared rig, the
// default scene, and documents with several clips, edited glTF clips, joint
// limits and IK targets in extras, as .gltf and .glb, must have 0 errors and
// 0 warnings. The validator (npm gltf-validator on Node.js) is installed by
// scripts/test.sh; without it the test fails in CI and skips elsewhere.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"
#include "engine/gltf_morph_rigs.h"
#include "kinema/document/bake_clip.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/file_io.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

bool validator_present() {
  return std::string(KINEMA_NODE).find("NOTFOUND") == std::string::npos &&
         std::filesystem::exists(std::string(KINEMA_GLTF_VALIDATOR) + "/gltf-validator/package.json");
}

#define REQUIRE_VALIDATOR()                                                                        \
  if (!validator_present()) {                                                                      \
    if (kinema_test::in_ci()) FAIL() << "the glTF-Validator is missing at " << KINEMA_GLTF_VALIDATOR; \
    GTEST_SKIP() << "the glTF-Validator is not installed (scripts/test.sh installs it)";           \
  }

kinema_test::CliResult validate(const std::vector<std::string>& files) {
  std::string command = quoted(KINEMA_NODE) + " " + quoted(kinema_test::source_path("tools/validate_gltf.js")) + " " +
                        quoted(KINEMA_GLTF_VALIDATOR);
  for (const std::string& f : files) command += " " + quoted(f);
  kinema_test::CliResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[4096];
  for (std::size_t n; pipe && (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) result.output.append(buffer, n);
  const int raw = pipe ? pclose(pipe) : -1;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return result;
}

// A Fox document with every clip baked, one key changed, an added clip, limits and targets.
std::string fox_document(const std::string& dir) {
  kinema::Document doc = kinema::open_document(kinema_test::shared_asset("gltf/Fox/Fox.glb"));
  doc.state.clips[1].tracks = kinema::bake_clip(doc, 1);
  doc.state.clips[1].tracks[3].keys[2].second += Eigen::Vector3d(0, 15, 0);
  kinema::Track wave;
  wave.bone = 5;
  wave.interpolation = kinema::Interpolation::Step;
  wave.keys = {{0.5, Eigen::Vector3d(0, 20, 0)}, {2.0, Eigen::Vector3d(10, -20, 0)}};
  doc.state.clips.push_back({"wave", 2.5, {wave}, -1, {}, {}});
  doc.state.skeleton[5].xzx_min = Eigen::Vector3d(-30, -40, -50);
  doc.state.skeleton[5].xzx_max = Eigen::Vector3d(30, 40, 50);
  doc.state.targets.push_back({6, Eigen::Vector3d(1, 2, 3), true});
  kinema::save_document(doc, dir + "/fox.kinema");
  return dir + "/fox.kinema";
}

}  // namespace

TEST(GltfValidator, EveryExportHasNoErrorsAndNoWarnings) {
  REQUIRE_VALIDATOR();
  REQUIRE_SHARED_ASSET(arm, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("gltf_validator");
  const std::vector<std::string> inputs = {arm,
                                           kinema_test::shared_asset("course/ikea-lamp.json"),
                                           kinema_test::shared_asset("gltf/Fox/Fox.glb"),
                                           kinema_test::shared_asset("gltf/RiggedFigure/RiggedFigure.gltf"),
                                           kinema_test::shared_asset("gltf/RiggedSimple/RiggedSimple.gltf"),
                                           kinema_test::shared_asset("gltf/SimpleSkin/SimpleSkin.gltf"),
                                           kinema_test::source_path("assets/default/figure.json"),
                                           fox_document(dir)};
  std::vector<std::string> written;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    for (const char* extension : {".gltf", ".glb"}) {
      const std::string out = dir + "/export" + std::to_string(i) + extension;
      const auto result = run_kinema("export " + quoted(inputs[i]) + " --out " + quoted(out));
      ASSERT_EQ(result.status, 0) << inputs[i] << ": " << result.output;
      written.push_back(out);
    }
  const auto report = validate(written);
  EXPECT_EQ(report.status, 0) << report.output;
  for (const std::string& file : written)
    EXPECT_NE(report.output.find(file + ": 0 errors, 0 warnings"), std::string::npos) << report.output;
}

TEST(GltfValidator, MorphTargetExportsHaveNoErrorsAndNoWarnings) {
  // The morph sample (assets/morph), a skinned mesh's targets with a LINEAR
  // weights channel, and a rigid part's with STEP and CUBICSPLINE ones.
  REQUIRE_VALIDATOR();
  const std::string dir = kinema_test::scratch_dir("gltf_validator_morphs");
  const std::vector<std::pair<std::string, gltf_test::GltfFile>> sources = {
      {"face", gltf_test::morph_chain_rig()},
      {"lid_step", gltf_test::morph_prop_rig("STEP")},
      {"lid_cubic", gltf_test::morph_prop_rig("CUBICSPLINE")}};
  std::vector<std::string> written;
  std::vector<std::pair<std::string, std::string>> files = {{"blob", kinema_test::source_path("assets/morph/blob.gltf")}};
  for (const auto& [name, file] : sources) {
    files.push_back({name, dir + "/" + name + ".gltf"});
    file.write_gltf(files.back().second);
  }
  // The sample is the project's own and must itself be valid.
  written.push_back(files.front().second);
  for (const auto& [name, source] : files) {
    for (const char* extension : {".gltf", ".glb"}) {
      const std::string out = dir + "/" + name + "_export" + extension;
      const auto result = run_kinema("export " + quoted(source) + " --out " + quoted(out));
      ASSERT_EQ(result.status, 0) << name << ": " << result.output;
      written.push_back(out);
    }
  }
  const auto report = validate(written);
  EXPECT_EQ(report.status, 0) << report.output;
  for (const std::string& file : written)
    EXPECT_NE(report.output.find(file + ": 0 errors, 0 warnings"), std::string::npos) << report.output;
}

TEST(GltfValidator, ReportsAFileThatBreaksTheSpecification) {
  // The check can fail: an accessor that claims more elements than its view holds.
  REQUIRE_VALIDATOR();
  REQUIRE_SHARED_ASSET(arm, "course/robot-arm.json");
  const std::string dir = kinema_test::scratch_dir("gltf_validator_broken");
  ASSERT_EQ(run_kinema("export " + quoted(arm) + " --out " + dir + "/arm.gltf").status, 0);
  std::string text = kinema::read_file(dir + "/arm.gltf");
  const std::string from = "\"count\": 4646";
  ASSERT_NE(text.find(from), std::string::npos);
  kinema::write_file_atomically(dir + "/broken.gltf", text.replace(text.find(from), from.size(), "\"count\": 9999"));
  const auto report = validate({dir + "/broken.gltf"});
  EXPECT_EQ(report.status, 1) << report.output;
  EXPECT_NE(report.output.find("ACCESSOR_TOO_LONG"), std::string::npos) << report.output;
}

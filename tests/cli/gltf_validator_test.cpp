// The Khronos glTF-Validator on what Kinema exports: every shared rig, the
// default scene, an FBX with blend shapes (morph targets), and documents with several clips, edited glTF clips, joint
// limits and IK targets in extras, as .gltf and .glb, must have 0 errors and
// 0 warnings, but for the warnings a glTF source has itself, which an export
// that keeps the file keeps. The validator (npm gltf-validator on Node.js) is installed by
// scripts/test.sh; without it the test fails in CI and skips elsewhere.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"
#include "gltf_validator.h"
#include "engine/gltf_morph_rigs.h"
#include "kinema/document/bake_clip.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;
using kinema_test::validate;

namespace {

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
                                           kinema_test::source_path("fuzz/seeds/assimp/blend_shapes.fbx"),
                                           fox_document(dir)};
  // An export from a glTF source keeps the file as it came, so it keeps the
  // source's own warnings (the sample rigs' skinned mesh nodes under another
  // node, joints with zero weights) and adds none.
  const auto sources = validate(inputs);
  std::vector<std::string> written;
  std::vector<std::pair<int, int>> expected;  // errors, warnings
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const bool gltf = inputs[i].find(".gl") != std::string::npos;
    for (const char* extension : {".gltf", ".glb"}) {
      const std::string out = dir + "/export" + std::to_string(i) + extension;
      const auto result = run_kinema("export " + quoted(inputs[i]) + " --out " + quoted(out));
      ASSERT_EQ(result.status, 0) << inputs[i] << ": " << result.output;
      written.push_back(out);
      expected.push_back({0, gltf ? kinema_test::validator_counts(sources, inputs[i]).second : 0});
    }
  }
  const auto report = validate(written);
  for (std::size_t k = 0; k < written.size(); ++k)
    EXPECT_EQ(kinema_test::validator_counts(report, written[k]), expected[k]) << written[k] << "\n" << report.output;
}

TEST(GltfValidator, MorphTargetExportsHaveNoErrorsAndNoWarnings) {
  // The morph sample (assets/morph), a skinned mesh's targets with a LINEAR
  // weights channel, and a rigid part's with STEP and CUBICSPLINE ones, each
  // exported by the command (from the file) and rebuilt from the model (as a
  // rig of another format is). The hand-written sources leave out accessor
  // bounds, which an export from them keeps out: that one may have their
  // errors, and no more.
  REQUIRE_VALIDATOR();
  const std::string dir = kinema_test::scratch_dir("gltf_validator_morphs");
  const std::vector<std::pair<std::string, gltf_test::GltfFile>> sources = {
      {"face", gltf_test::morph_chain_rig()},
      {"lid_step", gltf_test::morph_prop_rig("STEP")},
      {"lid_cubic", gltf_test::morph_prop_rig("CUBICSPLINE")}};
  std::vector<std::pair<std::string, std::string>> files = {{"blob", kinema_test::source_path("assets/morph/blob.gltf")}};
  for (const auto& [name, file] : sources) {
    files.push_back({name, dir + "/" + name + ".gltf"});
    file.write_gltf(files.back().second);
  }
  std::vector<std::string> clean = {files.front().second}, from_source;  // the sample is the project's own
  for (const auto& [name, source] : files) {
    const kinema::Model model = kinema::load_gltf(source);
    std::vector<int> clips(model.clips.size());
    for (std::size_t k = 0; k < clips.size(); ++k) clips[k] = static_cast<int>(k);
    for (const char* extension : {".gltf", ".glb"}) {
      const std::string out = dir + "/" + name + "_export" + extension;
      const auto result = run_kinema("export " + quoted(source) + " --out " + quoted(out));
      ASSERT_EQ(result.status, 0) << name << ": " << result.output;
      from_source.push_back(out);
      clean.push_back(dir + "/" + name + "_rebuilt" + extension);
      kinema::export_gltf(model, clips, 60.0, clean.back(), "");
    }
  }
  const auto report = validate(clean);
  EXPECT_EQ(report.status, 0) << report.output;
  for (const std::string& file : clean)
    EXPECT_NE(report.output.find(file + ": 0 errors, 0 warnings"), std::string::npos) << report.output;
  std::vector<std::string> all;
  for (const auto& [name, source] : files) all.push_back(source);
  all.insert(all.end(), from_source.begin(), from_source.end());
  const auto kept = validate(all);
  auto counts = [&](const std::string& file) { return kinema_test::validator_counts(kept, file); };
  for (std::size_t k = 0; k < from_source.size(); ++k) {
    const auto [errors, warnings] = counts(from_source[k]);
    const auto [source_errors, source_warnings] = counts(files[k / 2].second);
    ASSERT_GE(source_errors, 0) << kept.output;
    EXPECT_LE(errors, source_errors) << from_source[k] << "\n" << kept.output;
    EXPECT_LE(warnings, source_warnings) << from_source[k] << "\n" << kept.output;
    EXPECT_GE(errors, 0) << kept.output;
  }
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

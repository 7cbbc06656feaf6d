// Round trips keep every feature of the source (SPEC §4): scripts/gltf_round_trip.py
// exports each glTF file the tests use with `kinema export` (as .gltf and .glb)
// and compares source and export feature by feature (scripts/gltf_features.py:
// vertex attributes, morph targets, materials, textures and image bytes,
// cameras, lights, nodes and names, scenes, skins, animations, extensions,
// extras), checks that the .glb is no larger than its source, and runs the
// Khronos validator on it. The files: one small glTF per feature
// (scripts/make_feature_gltfs.py), the rigs the C++ tests write
// (tests/engine/gltf_*.h), the project's assets, the fuzz seeds and the
// shared rigs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cli_run.h"
#include "engine/gltf_morph_rigs.h"
#include "engine/gltf_rigid_rigs.h"
#include "engine/gltf_textured_quad.h"
#include "gltf_validator.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_command;

namespace {

// The glTF files under a folder of the repository, sorted.
std::vector<std::string> gltf_files(const std::string& folder) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kinema_test::source_path(folder))) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".gltf" || extension == ".glb")) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(GltfRoundTrip, EveryFeatureOfEveryTestFileComesBackOutOfExport) {
  REQUIRE_VALIDATOR();
  REQUIRE_SHARED_ASSET(fox, "gltf/Fox/Fox.glb");
  const std::string dir = kinema_test::scratch_dir("gltf_round_trip");
  const auto made = run_command("python3 " + quoted(kinema_test::source_path("scripts/make_feature_gltfs.py")) + " " +
                        quoted(dir + "/features"));
  ASSERT_EQ(made.status, 0) << made.output;

  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/features"))
    if (entry.path().extension() != ".bin" && entry.path().extension() != ".png") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  const std::vector<std::pair<std::string, gltf_test::GltfFile>> written = {
      {"morph_chain", gltf_test::morph_chain_rig()},         {"morph_prop_step", gltf_test::morph_prop_rig("STEP")},
      {"morph_prop_cubic", gltf_test::morph_prop_rig("CUBICSPLINE")}, {"mechanical", gltf_test::mechanical_rig()},
      {"character_with_prop", gltf_test::character_with_prop()}, {"two_joint", gltf_test::two_joint_rig()},
      {"textured_quad", gltf_test::textured_quad()}};
  std::filesystem::create_directories(dir + "/rigs");
  for (const auto& [name, file] : written) {
    files.push_back(dir + "/rigs/" + name + ".gltf");
    file.write_gltf(files.back());
  }
  for (const char* folder : {"assets", "fuzz/seeds/gltf"})
    for (const std::string& file : gltf_files(folder)) files.push_back(file);
  files.push_back(fox);
  for (const char* rig : {"gltf/RiggedFigure/RiggedFigure.gltf", "gltf/RiggedSimple/RiggedSimple.gltf",
                          "gltf/SimpleSkin/SimpleSkin.gltf"})
    files.push_back(kinema_test::shared_asset(rig));
  ASSERT_GE(files.size(), 25u);

  std::string command = "python3 " + quoted(kinema_test::source_path("scripts/gltf_round_trip.py")) + " --kinema " +
                        quoted(KINEMA_CLI_PATH) + " --work " + quoted(dir + "/exports") + " --validator " +
                        quoted(KINEMA_GLTF_VALIDATOR);
  for (const std::string& file : files) command += " " + quoted(file);
  const auto report = run_command(command);
  EXPECT_EQ(report.status, 0) << report.output;
  EXPECT_NE(report.output.find(std::to_string(files.size()) + " of " + std::to_string(files.size()) + " files ok"),
            std::string::npos)
      << report.output;
}

TEST(GltfRoundTrip, TheComparisonFindsALostFeature) {
  // The check can fail: a copy of a feature file without its COLOR_0 set.
  const std::string dir = kinema_test::scratch_dir("gltf_round_trip_lost");
  ASSERT_EQ(run_command("python3 " + quoted(kinema_test::source_path("scripts/make_feature_gltfs.py")) + " " + quoted(dir)).status, 0);
  std::string text = kinema_test::file_text(dir + "/attributes.gltf");
  const std::size_t colour = text.find("\"COLOR_0\"");
  ASSERT_NE(colour, std::string::npos);
  text.replace(colour, 9, "\"_LOST_0\"");
  std::ofstream(dir + "/lost.gltf") << text;
  const auto report = run_command("python3 " + quoted(kinema_test::source_path("scripts/gltf_features.py")) + " compare " +
                          quoted(dir + "/attributes.gltf") + " " + quoted(dir + "/lost.gltf"));
  EXPECT_EQ(report.status, 1) << report.output;
  EXPECT_NE(report.output.find("COLOR_0"), std::string::npos) << report.output;
}

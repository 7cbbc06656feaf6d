// kinema export as a user runs it: the real binary writing real files.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_run.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/offline/load_gltf.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

std::string figure() { return quoted(kinema_test::source_path("assets/default/figure.json")); }

}  // namespace

TEST(ExportCli, HelpStatesTheSamplingTolerance) {
  const auto result = run_kinema("export --help");
  EXPECT_EQ(result.status, 0);
  EXPECT_NE(result.output.find("usage: kinema export"), std::string::npos);
  EXPECT_NE(result.output.find("2e-5"), std::string::npos);
}

TEST(ExportCli, WritesAGltfThatLoadsWithTheFiguresBonesAndClip) {
  const std::string out = kinema_test::scratch_dir("ExportCli.Writes") + "/figure.gltf";
  const auto result = run_kinema("export " + figure() + " --out " + quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const kinema::Model original = kinema::load_course_rig(kinema_test::source_path("assets/default/figure.json"));
  const kinema::Model exported = kinema::load_gltf(out);
  EXPECT_EQ(exported.skeleton.size(), original.skeleton.size());
  EXPECT_EQ(exported.V.rows(), original.V.rows());
  ASSERT_EQ(exported.clips.size(), original.clips.size());
  EXPECT_NEAR(exported.clips[0].duration(), original.clips[0].duration(), 1e-6);
}

TEST(ExportCli, GlbExtensionWritesBinaryGltf) {
  const std::string out = kinema_test::scratch_dir("ExportCli.Glb") + "/figure.GLB";
  ASSERT_EQ(run_kinema("export " + figure() + " --clip 0 --fps 30 --out " + quoted(out)).status, 0);
  EXPECT_EQ(kinema_test::file_text(out).substr(0, 4), "glTF");
}

TEST(ExportCli, CompressMeshoptWritesTheExtensionAndLoadsAsThePlainFile) {
  const std::string dir = kinema_test::scratch_dir("ExportCli.Compress");
  ASSERT_EQ(run_kinema("export " + figure() + " --out " + quoted(dir + "/plain.glb")).status, 0);
  const auto result = run_kinema("export " + figure() + " --compress meshopt --out " + quoted(dir + "/packed.glb"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(kinema_test::file_text(dir + "/packed.glb").find("\"extensionsRequired\":[\"EXT_meshopt_compression\"]"),
            std::string::npos);
  EXPECT_LT(std::filesystem::file_size(dir + "/packed.glb"), std::filesystem::file_size(dir + "/plain.glb") / 2);
  const kinema::Model plain = kinema::load_gltf(dir + "/plain.glb"), packed = kinema::load_gltf(dir + "/packed.glb");
  EXPECT_EQ(packed.V, plain.V);
  EXPECT_EQ(packed.skin.weights, plain.skin.weights);
  const auto info = run_kinema("info " + quoted(dir + "/packed.glb"));
  EXPECT_NE(info.output.find("read: EXT_meshopt_compression, decoded on load"), std::string::npos) << info.output;
  EXPECT_EQ(run_kinema("info " + quoted(dir + "/plain.glb")).output.find("read:"), std::string::npos);
}

TEST(ExportCli, CompressWithAnotherCodecIsAUsageError) {
  const std::string out = kinema_test::scratch_dir("ExportCli.CompressOther") + "/x.glb";
  const auto draco = run_kinema("export " + figure() + " --compress draco --out " + quoted(out));
  EXPECT_EQ(draco.status, 2);
  EXPECT_NE(draco.output.find("--compress draco is not written: Kinema writes meshopt"), std::string::npos) << draco.output;
  EXPECT_EQ(run_kinema("export " + figure() + " --compress zip --out " + quoted(out)).status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ExportCli, MissingOutIsAUsageError) {
  const auto result = run_kinema("export " + figure());
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("kinema: error: --out"), std::string::npos) << result.output;
}

TEST(ExportCli, FpsOutOfRangeIsAUsageError) {
  const std::string out = kinema_test::scratch_dir("ExportCli.Fps") + "/x.gltf";
  EXPECT_EQ(run_kinema("export " + figure() + " --fps 0 --out " + quoted(out)).status, 2);
  EXPECT_EQ(run_kinema("export " + figure() + " --fps fast --out " + quoted(out)).status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ExportCli, UnknownClipIsAFileError) {
  const std::string out = kinema_test::scratch_dir("ExportCli.Clip") + "/x.gltf";
  const auto result = run_kinema("export " + figure() + " --clip 7 --out " + quoted(out));
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: "), std::string::npos);
  EXPECT_NE(result.output.find("figure.json"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ExportCli, MissingInputNamesTheFile) {
  const std::string out = kinema_test::scratch_dir("ExportCli.MissingInput") + "/x.gltf";
  const auto result = run_kinema("export /nonexistent/rig.json --out " + quoted(out));
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: /nonexistent/rig.json"), std::string::npos) << result.output;
}

TEST(ExportCli, UnwritableOutputLeavesNothing) {
  const std::string dir = kinema_test::scratch_dir("ExportCli.Unwritable");
  const auto result = run_kinema("export " + figure() + " --out " + quoted(dir + "/missing/x.gltf"));
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("kinema: error: " + dir + "/missing/x.gltf"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

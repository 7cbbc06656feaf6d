// glTF materials through the real binary: info lists them, render draws the
// texture, render --clay the plain grey (gltf_textured_quad.h).
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "engine/gltf_textured_quad.h"
#include "kinema/offline/decode_image.h"
#include "kinema/offline/file_io.h"
#include "test_assets.h"

using kinema_test::quoted;
using kinema_test::run_kinema;

namespace {

std::string written_quad(const std::string& name) {
  const std::string path = kinema_test::scratch_dir("material_cli_" + name) + "/quad.gltf";
  gltf_test::textured_quad().write_gltf(path);
  return path;
}

// The centre pixel of a PNG.
std::array<int, 3> centre(const std::string& png) {
  const std::string bytes = kinema::read_file(png);
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  kinema::decode_image(png, "", std::vector<unsigned char>(bytes.begin(), bytes.end()), 1u << 24, width, height, rgba);
  const std::uint8_t* p = &rgba[(std::size_t(height / 2) * width + width / 2) * 4];
  return {p[0], p[1], p[2]};
}

}  // namespace

TEST(MaterialCli, InfoListsMaterialsAndTextures) {
  const auto result = run_kinema("info " + quoted(written_quad("info")) + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const auto info = nlohmann::json::parse(result.output);
  ASSERT_EQ(info["materials"].size(), 1u);
  EXPECT_EQ(info["materials"][0]["name"], "painted");
  EXPECT_EQ(info["materials"][0]["texture"], 0);
  ASSERT_EQ(info["textures"].size(), 1u);
  EXPECT_EQ(info["textures"][0]["width"], 4);
  const auto text = run_kinema("info " + quoted(written_quad("info_text")));
  EXPECT_NE(text.output.find("materials: 1, textures: 1 4x4"), std::string::npos) << text.output;
}

TEST(MaterialCli, RenderDrawsTheTextureAndClayTheGrey) {
  setenv("KINEMA_VALIDATION", "1", 1);
  const std::string rig = written_quad("render");
  const std::string dir = std::filesystem::path(rig).parent_path().string();
  const std::string common = "render " + quoted(rig) + " --yaw 0 --pitch 0 --no-bones --no-grid --size 64x64 --out ";
  const auto painted = run_kinema(common + quoted(dir + "/painted.png"));
  ASSERT_EQ(painted.status, 0) << painted.output;
  EXPECT_EQ(painted.output.find("kinema: vulkan "), std::string::npos) << "validation: " << painted.output;
  ASSERT_EQ(run_kinema(common + quoted(dir + "/clay.png") + " --clay").status, 0);
  // The image centre is the quad's centre, where texels (1..2, 1..2) meet; each of them, lit, is at
  // least 35 darker than the lit clay grey (about 170, 175, 184) in red.
  const auto p = centre(dir + "/painted.png"), c = centre(dir + "/clay.png");
  EXPECT_GT(c[0] - p[0], 30) << p[0] << " " << p[1] << " " << p[2] << " vs " << c[0] << " " << c[1] << " " << c[2];
  EXPECT_LT(std::abs(c[2] - c[0]), 20) << "clay is grey: " << c[0] << " " << c[1] << " " << c[2];
  EXPECT_NE(run_kinema("render --help").output.find("--clay"), std::string::npos);
}

TEST(MaterialCli, ACorruptImageIsReportedByRenderWhichDrawsItNotByInfo) {
  setenv("KINEMA_VALIDATION", "1", 1);
  gltf_test::GltfFile f = gltf_test::textured_quad();
  const std::string png = gltf_test::png_rgba(4, 4, gltf_test::quad_texels());
  f.doc["images"][0] = {{"bufferView", f.add_view(png.substr(0, png.size() - 30))}, {"mimeType", "image/png"}};
  const std::string dir = kinema_test::scratch_dir("material_cli_corrupt");
  const std::string rig = dir + "/quad.gltf", out = dir + "/drawn.png";
  f.write_gltf(rig);
  const auto info = run_kinema("info " + quoted(rig));
  EXPECT_EQ(info.status, 0) << "info never decodes the pixels: " << info.output;
  EXPECT_NE(info.output.find("textures: 1 4x4"), std::string::npos) << info.output;
  const auto drawn = run_kinema("render " + quoted(rig) + " --size 32x32 --out " + quoted(out));
  EXPECT_NE(drawn.status, 0);
  EXPECT_NE(drawn.output.find("kinema: error: " + rig + ": images[0]: cannot be decoded"), std::string::npos)
      << drawn.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing half-written";
}

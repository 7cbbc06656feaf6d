// glTF materials: base colour factors, textures (TEXCOORD_0, sampler modes)
// and their images, which follow the buffers' rules (nothing outside the
// model's folder) and are size-checked at load, from their headers, and
// decoded only when their pixels are first asked for.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "engine/gltf_textured_quad.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

std::string written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_material_" + name) + "/quad.gltf";
  f.write_gltf(path);
  return path;
}

kinema::Error error_of(const GltfFile& f, const std::string& name) {
  try {
    kinema::load_gltf(written(f, name));
  } catch (const kinema::Error& e) {
    return e;
  }
  ADD_FAILURE() << "loaded";
  return kinema::Error("", "", "");
}

void expect_quad_texture(const kinema::Texture& texture) {
  EXPECT_EQ(texture.width, 4);
  EXPECT_EQ(texture.height, 4);
  EXPECT_EQ(texture.rgba(), quad_texels());
}

}  // namespace

TEST(GltfMaterials, BaseColourFactorTextureAndSamplerAreRead) {
  GltfFile f = textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 0.25, 1.0, 1.0};
  const kinema::Model model = kinema::load_gltf(written(f, "read"));
  ASSERT_EQ(model.materials.size(), 1u);
  EXPECT_EQ(model.materials[0].name, "painted");
  EXPECT_EQ(model.materials[0].base_colour, Eigen::Vector4d(0.5, 0.25, 1.0, 1.0));
  ASSERT_EQ(model.materials[0].base_colour_texture, 0);
  ASSERT_EQ(model.textures.size(), 1u);
  const kinema::Texture& texture = model.textures[0];
  expect_quad_texture(texture);
  EXPECT_EQ(texture.wrap_s, kinema::TextureWrap::ClampToEdge);
  EXPECT_EQ(texture.wrap_t, kinema::TextureWrap::ClampToEdge);
  EXPECT_EQ(texture.mag_filter, kinema::TextureFilter::Nearest);
  EXPECT_EQ(texture.min_filter, kinema::TextureFilter::Nearest);
  EXPECT_FALSE(texture.mipmaps);
  EXPECT_EQ(model.face_material, std::vector<int>({0, 0}));
  ASSERT_EQ(model.UV.rows(), 4);
  EXPECT_EQ(model.UV.row(0), Eigen::RowVector2d(0, 1));
  EXPECT_EQ(model.UV.row(3), Eigen::RowVector2d(0, 0));
}

TEST(GltfMaterials, SamplerModesMapOneToOne) {
  GltfFile f = textured_quad();
  f.doc["samplers"][0] = {{"magFilter", 9729}, {"minFilter", 9985}, {"wrapS", 33648}};
  const kinema::Texture texture = kinema::load_gltf(written(f, "modes")).textures.at(0);
  EXPECT_EQ(texture.wrap_s, kinema::TextureWrap::MirroredRepeat);
  EXPECT_EQ(texture.wrap_t, kinema::TextureWrap::Repeat) << "glTF's default";
  EXPECT_EQ(texture.mag_filter, kinema::TextureFilter::Linear);
  EXPECT_EQ(texture.min_filter, kinema::TextureFilter::Linear);
  EXPECT_TRUE(texture.mipmaps);
  EXPECT_EQ(texture.mipmap_filter, kinema::TextureFilter::Nearest) << "LINEAR_MIPMAP_NEAREST";
}

TEST(GltfMaterials, AFactorAloneNeedsNoTexture) {
  GltfFile f = textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"] = {{"baseColorFactor", {0.2, 0.4, 0.6, 1.0}}};
  f.doc.erase("textures");
  f.doc.erase("images");
  f.doc.erase("samplers");
  const kinema::Model model = kinema::load_gltf(written(f, "factor"));
  EXPECT_EQ(model.materials.at(0).base_colour_texture, -1);
  EXPECT_TRUE(model.textures.empty());
  EXPECT_EQ(model.materials[0].base_colour, Eigen::Vector4d(0.2, 0.4, 0.6, 1.0));
}

TEST(GltfMaterials, APrimitiveWithoutAMaterialIsMinusOne) {
  GltfFile f = textured_quad();
  f.doc["meshes"][0]["primitives"][0].erase("material");
  EXPECT_EQ(kinema::load_gltf(written(f, "none")).face_material, std::vector<int>({-1, -1}));
}

TEST(GltfMaterials, ImagesComeFromDataUrisAndFilesBesideTheModel) {
  GltfFile f = textured_quad();
  const std::string png = png_rgba(4, 4, quad_texels());
  f.doc["images"][0] = {{"uri", "data:image/png;base64," + base64_encode(png)}};
  expect_quad_texture(kinema::load_gltf(written(f, "data_uri")).textures.at(0));
  f.doc["images"][0] = {{"uri", "painted.png"}};
  const std::string path = written(f, "file");
  std::ofstream(std::filesystem::path(path).parent_path() / "painted.png", std::ios::binary) << png;
  expect_quad_texture(kinema::load_gltf(path).textures.at(0));
}

TEST(GltfMaterials, TheFoxHasItsEmbeddedPngAndUvs) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const kinema::Model model = kinema::load_gltf(path);
  ASSERT_EQ(model.textures.size(), 1u);
  ASSERT_EQ(model.materials.size(), 1u);
  EXPECT_EQ(model.materials[0].base_colour_texture, 0);
  EXPECT_EQ(model.UV.rows(), model.V.rows());
  // The PNG's own header (IHDR: width, height, big-endian at bytes 16 and 20), read independently.
  const ReferenceGltf reference(path);
  const json& view = reference.doc["bufferViews"][reference.doc["images"][0]["bufferView"].get<int>()];
  const std::string png = reference.buffers[0].substr(view.value("byteOffset", 0), view["byteLength"].get<std::size_t>());
  auto word = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(std::uint32_t(model.textures[0].width), word(16));
  EXPECT_EQ(std::uint32_t(model.textures[0].height), word(20));
  EXPECT_TRUE(model.textures[0].mipmaps) << "minFilter LINEAR_MIPMAP_LINEAR";
}

TEST(GltfMaterials, RefusesAnImageOutsideTheModelsFolder) {
  GltfFile f = textured_quad();
  f.doc["images"][0] = {{"uri", "../outside.png"}};
  const std::string path = written(f, "outside");
  std::ofstream(std::filesystem::path(path).parent_path().parent_path() / "outside.png", std::ios::binary)
      << png_rgba(4, 4, quad_texels());
  try {
    kinema::load_gltf(path);
    FAIL() << "loaded an image from outside the model's folder";
  } catch (const kinema::Error& e) {
    EXPECT_NE(e.place().find("../outside.png"), std::string::npos) << e.what();
  }
}

TEST(GltfMaterials, RefusesAMissingImageFile) {
  GltfFile f = textured_quad();
  f.doc["images"][0] = {{"uri", "missing.png"}};
  const kinema::Error e = error_of(f, "missing");
  EXPECT_EQ(e.place(), "images[0]");
  EXPECT_NE(e.problem().find("no image data"), std::string::npos) << e.what();
}

TEST(GltfMaterials, RefusesAnOversizedImageFromItsHeaderBeforeDecoding) {
  GltfFile f = textured_quad();
  // A header claiming 9000×1 pixels and no pixel data at all: only the header is read.
  const std::string header = big_endian(9000) + big_endian(1) + std::string("\x08\x06\x00\x00\x00", 5);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", header) + png_chunk("IEND", "");
  f.doc["images"][0] = {{"bufferView", f.add_view(png)}, {"mimeType", "image/png"}};
  const kinema::Error e = error_of(f, "oversized");
  EXPECT_EQ(e.place(), "images[0]");
  EXPECT_NE(e.problem().find("9000×1 pixels"), std::string::npos) << e.what();
}

TEST(GltfMaterials, RefusesBytesThatAreNeitherPngNorJpeg) {
  GltfFile f = textured_quad();
  f.doc["images"][0] = {{"bufferView", f.add_view("GIF89a not an image")}, {"mimeType", "image/png"}};
  EXPECT_NE(error_of(f, "gif").problem().find("neither a PNG nor a JPEG"), std::string::npos);
}

TEST(GltfMaterials, TexturesDecodeWhenTheirPixelsAreFirstAskedForOnceForEveryCopy) {
  const kinema::Model model = kinema::load_gltf(written(textured_quad(), "lazy"));
  ASSERT_EQ(model.textures.size(), 1u);
  const kinema::Texture copy = model.textures[0];
  EXPECT_FALSE(model.textures[0].decoded()) << "loading reads the image's header, not its pixels";
  EXPECT_EQ(copy.width, 4);
  EXPECT_EQ(copy.height, 4);
  EXPECT_EQ(copy.rgba(), quad_texels());
  EXPECT_TRUE(model.textures[0].decoded()) << "a copy shares the decoding";
  EXPECT_EQ(&model.textures[0].rgba(), &copy.rgba());
}

TEST(GltfMaterials, ThreadsAskingForThePixelsAtOnceGetOneDecoding) {
  const kinema::Model model = kinema::load_gltf(written(textured_quad(), "threads"));
  std::vector<const std::vector<std::uint8_t>*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) threads.emplace_back([&, i] { seen[i] = &model.textures[0].rgba(); });
  for (std::thread& t : threads) t.join();
  for (const auto* pixels : seen) {
    EXPECT_EQ(pixels, seen[0]);
    EXPECT_EQ(*pixels, quad_texels());
  }
}

TEST(GltfMaterials, ATruncatedPngLoadsAndIsRefusedWhenItsPixelsAreAskedFor) {
  GltfFile f = textured_quad();
  const std::string png = png_rgba(4, 4, quad_texels());
  f.doc["images"][0] = {{"bufferView", f.add_view(png.substr(0, png.size() - 30))}, {"mimeType", "image/png"}};
  const std::string path = written(f, "truncated");
  const kinema::Model model = kinema::load_gltf(path);  // its header is whole
  ASSERT_EQ(model.textures.size(), 1u);
  EXPECT_EQ(model.textures[0].width, 4);
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      model.textures[0].rgba();
      ADD_FAILURE() << "decoded a truncated PNG";
    } catch (const kinema::Error& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.place(), "images[0]");
      EXPECT_NE(e.problem().find("cannot be decoded"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(model.textures[0].decoded());
}

TEST(GltfMaterials, RefusesATexturedPrimitiveWithoutTexcoords) {
  GltfFile f = textured_quad();
  f.doc["meshes"][0]["primitives"][0]["attributes"].erase("TEXCOORD_0");
  EXPECT_NE(error_of(f, "no_uv").problem().find("no TEXCOORD_0"), std::string::npos);
}

TEST(GltfMaterials, RefusesAMaterialThatDoesNotExist) {
  GltfFile f = textured_quad();
  f.doc["meshes"][0]["primitives"][0]["material"] = 3;
  EXPECT_EQ(error_of(f, "bad_material").place(), "meshes[0].primitives[0].material");
}

TEST(GltfMaterials, RefusesABaseColourFactorOutsideZeroToOne) {
  GltfFile f = textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {1.5, 0, 0, 1};
  EXPECT_EQ(error_of(f, "factor_range").place(), "materials[0].pbrMetallicRoughness.baseColorFactor");
}

// Export keeps how a model looks: materials (base colour, metallic and
// roughness factors), base colour textures with their samplers, TEXCOORD_0,
// and one primitive per material. Checked by re-importing with load_gltf,
// which the material tests check against hand-written files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/gltf_textured_quad.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

kinema::Model load_quad(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("export_materials_" + name) + "/quad.gltf";
  f.write_gltf(path);
  return kinema::load_gltf(path);
}

kinema::Model reexported(const kinema::Model& model, const std::string& name, const std::string& extension) {
  const std::string path = kinema_test::scratch_dir("export_materials_" + name) + "/out" + extension;
  kinema::export_gltf(model, {}, 60.0, path, "");
  return kinema::load_gltf(path);
}

nlohmann::json exported_json(const kinema::Model& model) {
  kinema::GltfExportJob job;
  job.model = &model;
  job.Run();
  return nlohmann::json::parse(job.bytes);
}

void expect_same_looks(const kinema::Model& a, const kinema::Model& b) {
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t k = 0; k < a.materials.size(); ++k) {
    EXPECT_EQ(a.materials[k].name, b.materials[k].name);
    EXPECT_EQ(a.materials[k].base_colour, b.materials[k].base_colour);
    EXPECT_EQ(a.materials[k].metallic, b.materials[k].metallic);
    EXPECT_EQ(a.materials[k].roughness, b.materials[k].roughness);
    EXPECT_EQ(a.materials[k].base_colour_texture, b.materials[k].base_colour_texture);
  }
  ASSERT_EQ(a.textures.size(), b.textures.size());
  for (std::size_t k = 0; k < a.textures.size(); ++k) {
    const kinema::Texture &s = a.textures[k], &t = b.textures[k];
    EXPECT_EQ(s.width, t.width);
    EXPECT_EQ(s.height, t.height);
    EXPECT_TRUE(s.rgba() == t.rgba()) << "texture " << k << "'s pixels changed";
    EXPECT_EQ(s.wrap_s, t.wrap_s);
    EXPECT_EQ(s.wrap_t, t.wrap_t);
    EXPECT_EQ(s.mag_filter, t.mag_filter);
    EXPECT_EQ(s.min_filter, t.min_filter);
    EXPECT_EQ(s.mipmaps, t.mipmaps);
    if (s.mipmaps) {
      EXPECT_EQ(s.mipmap_filter, t.mipmap_filter);
    }
  }
}

}  // namespace

TEST(ExportMaterials, TheTexturedQuadComesBackWithItsMaterialTextureSamplerAndUvs) {
  GltfFile f = textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 0.25, 1.0, 0.75};
  f.doc["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 0.0;
  f.doc["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 0.375;
  f.doc["samplers"][0] = {{"magFilter", 9729}, {"minFilter", 9986}, {"wrapS", 33648}, {"wrapT", 10497}};
  const kinema::Model original = load_quad(f, "quad");
  ASSERT_EQ(original.materials.at(0).roughness, 0.375);
  for (const std::string extension : {".gltf", ".glb"}) {
    SCOPED_TRACE(extension);
    const kinema::Model back = reexported(original, "quad" + extension.substr(1), extension);
    expect_same_looks(original, back);
    EXPECT_EQ(back.face_material, original.face_material);
    EXPECT_EQ(back.UV, original.UV) << "the quad's uvs are exact in float";
  }
}

TEST(ExportMaterials, EachMaterialOfAMeshGetsItsOwnPrimitive) {
  kinema::Model model = load_quad(textured_quad(), "two");
  kinema::Material plain;
  plain.name = "plain";
  plain.base_colour = Eigen::Vector4d(0.25, 0.5, 0.75, 1.0);
  model.materials.push_back(plain);
  model.face_material = {1, 0};
  const nlohmann::json doc = exported_json(model);
  const nlohmann::json& primitives = doc["meshes"][0]["primitives"];
  ASSERT_EQ(primitives.size(), 2u);
  EXPECT_EQ(primitives[0]["material"], 0);
  EXPECT_EQ(primitives[1]["material"], 1);
  EXPECT_EQ(primitives[0]["attributes"], primitives[1]["attributes"]) << "the primitives share their vertices";
  EXPECT_EQ(doc["images"][0]["mimeType"], "image/png");
  const kinema::Model back = reexported(model, "two", ".glb");
  expect_same_looks(model, back);
  std::vector<int> sorted = back.face_material;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, std::vector<int>({0, 1}));
}

TEST(ExportMaterials, AModelWithoutMaterialsWritesNone) {
  kinema::Model model = load_quad(textured_quad(), "none");
  model.materials.clear();
  model.textures.clear();
  model.face_material.clear();
  model.UV.resize(0, 2);
  const nlohmann::json doc = exported_json(model);
  EXPECT_FALSE(doc.contains("materials"));
  EXPECT_FALSE(doc.contains("images"));
  EXPECT_FALSE(doc["meshes"][0]["primitives"][0].contains("material"));
  EXPECT_FALSE(doc["meshes"][0]["primitives"][0]["attributes"].contains("TEXCOORD_0"));
}

TEST(ExportMaterials, TheFoxKeepsItsTextureAndUvs) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const kinema::Model fox = kinema::load_gltf(path);
  const kinema::Model back = reexported(fox, "fox", ".glb");
  expect_same_looks(fox, back);
  ASSERT_EQ(back.UV.rows(), fox.UV.rows());
  EXPECT_LE((back.UV - fox.UV).cwiseAbs().maxCoeff(), 0.0) << "uvs are stored as the floats they were read from";
}

TEST(GltfMaterials, MetallicAndRoughnessFactorsAreReadAndDefaultToOne) {
  GltfFile f = textured_quad();
  EXPECT_EQ(load_quad(f, "defaults").materials.at(0).metallic, 1.0);
  EXPECT_EQ(load_quad(f, "defaults").materials.at(0).roughness, 1.0);
  f.doc["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 0.25;
  EXPECT_EQ(load_quad(f, "metallic").materials.at(0).metallic, 0.25);
}

TEST(GltfMaterials, RefusesARoughnessFactorOutsideZeroToOne) {
  GltfFile f = textured_quad();
  f.doc["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 1.5;
  try {
    load_quad(f, "rough");
    FAIL() << "loaded";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.place(), "materials[0].pbrMetallicRoughness.roughnessFactor");
  }
}

// Validate(): one test per material rule.

namespace {

void expect_rejected(const kinema::Model& m, const std::string& problem) {
  kinema::GltfExportJob job;
  job.model = &m;
  try {
    job.Run();
    ADD_FAILURE() << "exported";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
  EXPECT_TRUE(job.bytes.empty());
}

}  // namespace

TEST(ExportMaterialsValidate, RejectsUvsOfTheWrongSize) {
  kinema::Model m = load_quad(textured_quad(), "v_uv");
  m.UV.conservativeResize(3, 2);
  expect_rejected(m, "texture coordinates");
}

TEST(ExportMaterialsValidate, RejectsFaceMaterialsOfTheWrongCountOrMissing) {
  kinema::Model m = load_quad(textured_quad(), "v_faces");
  m.face_material = {0};
  expect_rejected(m, "face materials for 1 triangles");
  m.face_material = {0, 1};
  expect_rejected(m, "names material 1");
}

TEST(ExportMaterialsValidate, RejectsAFactorOutsideZeroToOne) {
  kinema::Model m = load_quad(textured_quad(), "v_factor");
  m.materials[0].metallic = 2.0;
  expect_rejected(m, "outside [0, 1]");
}

TEST(ExportMaterialsValidate, RejectsAMissingTextureOrATextureWithoutUvs) {
  kinema::Model m = load_quad(textured_quad(), "v_texture");
  m.materials[0].base_colour_texture = 1;
  expect_rejected(m, "names texture 1");
  m.materials[0].base_colour_texture = 0;
  m.UV.resize(0, 2);
  expect_rejected(m, "no texture coordinates");
}

TEST(ExportMaterialsValidate, RejectsATextureWhosePixelsDoNotMatchItsSize) {
  kinema::Model m = load_quad(textured_quad(), "v_pixels");
  std::vector<std::uint8_t> short_of_a_byte = m.textures[0].rgba();
  short_of_a_byte.pop_back();
  m.textures[0].set_rgba(short_of_a_byte);
  expect_rejected(m, "pixels do not match");
}

// What a glTF file holds that Kinema reads past is named (SPEC §4: never
// dropped silently): one line per kind with its places, empty for a file of
// nothing but what Kinema keeps, such as its own export.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/gltf_morph_rigs.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

kinema::Model load_written(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_unkept_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return kinema::load_gltf(path);
}

bool has_line(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

}  // namespace

TEST(GltfUnkept, AFileOfKeptPartsOnlyNamesNothing) {
  const kinema::Model model = load_written(two_joint_rig(), "plain");
  EXPECT_TRUE(model.unkept.empty()) << joined(model.unkept);
}

TEST(GltfUnkept, KinemasOwnExportNamesNothing) {
  const kinema::Model model = load_written(morph_chain_rig(), "own");
  const std::string out = kinema_test::scratch_dir("gltf_unkept_own_export") + "/out.gltf";
  kinema::export_gltf(model, {0}, 60.0, out, "");
  const kinema::Model back = kinema::load_gltf(out);
  EXPECT_TRUE(back.unkept.empty()) << joined(back.unkept);
}

TEST(GltfUnkept, EachPartKinemaReadsPastIsNamedWithItsPlace) {
  GltfFile f = morph_chain_rig();
  f.doc["cameras"] = json::array({{{"name", "Shot"}, {"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
  f.doc["extensionsUsed"] = {"KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"};
  f.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({{{"type", "point"}, {"name", "Key"}}})}}}};
  json& primitive = f.doc["meshes"][0]["primitives"][0];
  primitive["attributes"]["COLOR_0"] = f.floats({1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1}, "VEC4", 4);
  primitive["attributes"]["TEXCOORD_1"] = f.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
  primitive["targets"][1]["TANGENT"] = f.floats({0, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC3", 3);
  f.doc["textures"] = json::array({json::object()});  // no image: only a base colour texture is decoded
  f.doc["materials"] = json::array({{{"name", "skin"},
                                     {"normalTexture", {{"index", 0}}},
                                     {"doubleSided", true},
                                     {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}}}});
  // An empty node grouping the skeleton, a second scene, and an application's extras.
  f.doc["nodes"].push_back({{"name", "Armature"}, {"children", {0}}, {"extras", {{"blender", 1}}}});
  f.doc["scenes"] = json::array({{{"nodes", {3, 2}}}, {{"name", "Other"}, {"nodes", json::array()}}});
  const kinema::Model model = load_written(f, "all");
  const std::vector<std::string>& lines = model.unkept;
  EXPECT_TRUE(has_line(lines, "cameras (cameras[0] \"Shot\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "KHR_lights_punctual lights (lights[0] \"Key\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "vertex attribute COLOR_0 (meshes[0].primitives[0])")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "vertex attribute TEXCOORD_1 (meshes[0].primitives[0])")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "morph target TANGENT deltas (meshes[0].primitives[0].targets[1])")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "normal textures (materials[0] \"skin\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "doubleSided materials (materials[0] \"skin\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "material extension KHR_materials_emissive_strength (materials[0] \"skin\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "empty nodes (Kinema's rig bakes their transforms into what they hold) (nodes[3] \"Armature\")"))
      << joined(lines);
  EXPECT_TRUE(has_line(lines, "extras (nodes[3] \"Armature\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "scenes past the first (scenes[1] \"Other\")")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "extension KHR_texture_transform (extensionsUsed)")) << joined(lines);
  EXPECT_TRUE(has_line(lines, "names of skinned mesh nodes and meshes (Kinema's rig merges skinned meshes into one) "
                              "(nodes[2] \"face\" with meshes[0] \"face\")"))
      << joined(lines);
  EXPECT_EQ(lines.size(), 13u) << joined(lines);
}

TEST(GltfUnkept, ManyPlacesOfOneKindMakeOneLine) {
  GltfFile f = two_joint_rig();
  for (int k = 0; k < 4; ++k) f.doc["nodes"].push_back({{"name", "empty" + std::to_string(k)}});
  const kinema::Model model = load_written(f, "many");
  ASSERT_EQ(model.unkept.size(), 1u) << joined(model.unkept);
  EXPECT_EQ(model.unkept[0],
            "4 × empty nodes (Kinema's rig bakes their transforms into what they hold) (nodes[3] \"empty0\", nodes[4] \"empty1\" "
            "and 2 more)");
}

// Export from a glTF source (export_gltf.h, "From the source"): what the user
// did not change comes back as it came, what Kinema owns (clips, morph
// defaults, its extras) is written, and the export re-opens to the poses the
// model plays. The feature-by-feature comparison over many files is
// scripts/gltf_round_trip.py (ctest gltf_round_trip).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/gltf_morph_rigs.h"
#include "kinema/document/document.h"
#include "kinema/document/document_model.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/file_io.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace gltf_test;
using kinema::Model;

namespace {

std::string write(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("export_source_" + name) + "/" + name + ".gltf";
  f.write_gltf(path);
  return path;
}


double size_of(const Model& model) { return (model.V.colwise().maxCoeff() - model.V.colwise().minCoeff()).norm(); }

// Every clip of `back` plays as the same clip of `model`: within 1e-6 of the
// size at the times the export stores (every key of its channels; exact up to
// float storage), and within the export's sampling tolerance (2e-5, SPEC's
// LINEAR playback of what Kinema samples) halfway between them.
void expect_same_poses(const Model& model, const Model& back, const std::vector<int>& clips) {
  ASSERT_EQ(back.V.rows(), model.V.rows());
  ASSERT_EQ(back.clips.size(), clips.size());
  const double size = size_of(model);
  for (std::size_t k = 0; k < clips.size(); ++k) {
    const kinema::Clip& stored = back.clips[k];
    std::vector<double> times;
    for (const kinema::TransformChannel& channel : stored.transforms->channels)
      times.insert(times.end(), channel.times.begin(), channel.times.end());
    for (const kinema::MorphChannel& channel : stored.morph_channels)
      times.insert(times.end(), channel.times.begin(), channel.times.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    ASSERT_FALSE(times.empty());
    auto stray = [&](double t) {
      return (kinema_posed(back, static_cast<int>(k), t) - kinema_posed(model, clips[k], t)).rowwise().norm().maxCoeff() / size;
    };
    double at_keys = 0.0, between = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      at_keys = std::max(at_keys, stray(times[i]));
      // A step is stored as two keys a float apart; between them is no frame.
      if (i + 1 < times.size() && times[i + 1] - times[i] > 1e-5)
        between = std::max(between, stray(0.5 * (times[i] + times[i + 1])));
    }
    EXPECT_LT(at_keys, 1e-6) << "clip " << stored.name;
    EXPECT_LT(between, 2e-5) << "clip " << stored.name;
  }
}

// The export's JSON, and its one buffer (a .glb's BIN chunk).
struct Exported {
  nlohmann::json doc;
  std::string bin;
};

Exported read_glb(const std::string& path) {
  const std::string bytes = kinema::read_file(path);
  std::uint32_t json_length = 0, bin_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  Exported out;
  out.doc = nlohmann::json::parse(bytes.substr(20, json_length));
  if (bytes.size() > 28 + json_length) {
    std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
    out.bin = bytes.substr(28 + json_length, bin_length);
  }
  return out;
}

// The bytes an accessor's view holds (the exports pack each one tightly).
std::string view_bytes(const Exported& f, int accessor) {
  const nlohmann::json& view = f.doc["bufferViews"][f.doc["accessors"][accessor]["bufferView"].get<int>()];
  return f.bin.substr(view.value("byteOffset", 0), view["byteLength"].get<std::size_t>());
}

std::vector<int> all_clips(const Model& model) {
  std::vector<int> clips;
  for (std::size_t k = 0; k < model.clips.size(); ++k) clips.push_back(static_cast<int>(k));
  return clips;
}

// The morph chain with parts Kinema never draws: a camera on its own node,
// a COLOR_0 and a TEXCOORD_1 set, extras, an empty node grouping the rig.
GltfFile dressed_rig() {
  GltfFile f = morph_chain_rig();
  json& primitive = f.doc["meshes"][0]["primitives"][0];
  primitive["attributes"]["COLOR_0"] = f.floats({1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1}, "VEC4", 4);
  primitive["attributes"]["TEXCOORD_1"] = f.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
  f.doc["cameras"] = json::array({{{"name", "shot"}, {"type", "perspective"},
                                   {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"aspectRatio", 1.5}}}}});
  f.doc["nodes"].push_back({{"name", "camera"}, {"camera", 0}, {"translation", {0, 0, 5}}});
  f.doc["nodes"].push_back({{"name", "group"}, {"children", {0, 2, 3}}, {"extras", {{"note", "grouped"}}}});
  f.doc["scenes"] = json::array({{{"name", "main"}, {"nodes", {4}}}});
  f.doc["scene"] = 0;
  f.doc["extras"] = {{"author", "test"}};
  f.doc["asset"]["copyright"] = "Kinema tests";
  return f;
}

}  // namespace

TEST(ExportGltfSource, AFileNotEditedComesBackAsItCame) {
  const std::string path = write(dressed_rig(), "unedited");
  const Model model = kinema::load_gltf(path);
  const std::string out = std::filesystem::path(path).parent_path().string() + "/out.gltf";
  const kinema::GltfExportJob job = kinema::export_gltf(model, all_clips(model), 60.0, out, path);
  EXPECT_TRUE(job.left_out.empty());
  // Every accessor the source has is in use, so each keeps its index and
  // the JSON is the source's but for the buffer's URI.
  nlohmann::json source = nlohmann::json::parse(kinema::read_file(path)), exported = nlohmann::json::parse(kinema::read_file(out));
  source.erase("buffers");
  exported.erase("buffers");
  EXPECT_EQ(exported, source);
  expect_same_poses(model, kinema::load_gltf(out), all_clips(model));
}

TEST(ExportGltfSource, AnExportOfTheExportIsTheSameFile) {
  const std::string path = write(dressed_rig(), "again");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const Model model = kinema::load_gltf(path);
  kinema::export_gltf(model, all_clips(model), 60.0, dir + "/once.glb", path);
  const Model once = kinema::load_gltf(dir + "/once.glb");
  kinema::export_gltf(once, all_clips(once), 60.0, dir + "/twice.glb", dir + "/once.glb");
  EXPECT_EQ(kinema::read_file(dir + "/twice.glb"), kinema::read_file(dir + "/once.glb"));
}

TEST(ExportGltfSource, TheFoxComesBackNoLargerWithItsImageBytesAndClipsAsTheyCame) {
  REQUIRE_SHARED_ASSET(fox, "gltf/Fox/Fox.glb");
  const Model model = kinema::load_gltf(fox);
  const std::string out = kinema_test::scratch_dir("export_source_fox") + "/fox.glb";
  kinema::export_gltf(model, all_clips(model), 60.0, out, fox);
  EXPECT_LE(std::filesystem::file_size(out), std::filesystem::file_size(fox));
  const Exported source = read_glb(fox), exported = read_glb(out);
  ASSERT_EQ(exported.doc["images"].size(), source.doc["images"].size());
  auto image_bytes = [](const Exported& f, int image) {
    const nlohmann::json& view = f.doc["bufferViews"][f.doc["images"][image]["bufferView"].get<int>()];
    return f.bin.substr(view.value("byteOffset", 0), view["byteLength"].get<std::size_t>());
  };
  for (std::size_t i = 0; i < source.doc["images"].size(); ++i)
    EXPECT_EQ(image_bytes(exported, static_cast<int>(i)), image_bytes(source, static_cast<int>(i))) << "image " << i;
  EXPECT_EQ(exported.doc["animations"], source.doc["animations"]);
  expect_same_poses(model, kinema::load_gltf(out), all_clips(model));
}

TEST(ExportGltfSource, AnEditedClipKeepsEveryChannelOfTheNodesItDoesNotKey) {
  REQUIRE_SHARED_ASSET(fox, "gltf/Fox/Fox.glb");
  kinema::Document doc = kinema::make_document(std::make_shared<const Model>(kinema::load_gltf(fox)));
  const int edited = 1, bone = 5;
  kinema::Track track;
  track.bone = bone;
  track.keys = {{0.2, Eigen::Vector3d(0, 25, 0)}, {0.6, Eigen::Vector3d(10, -20, 5)}};
  doc.state.clips[edited].tracks = {track};
  const Model model = kinema::document_model(doc);
  const std::string out = kinema_test::scratch_dir("export_source_fox_edited") + "/fox.glb";
  kinema::export_gltf(model, all_clips(model), 60.0, out, fox);
  expect_same_poses(model, kinema::load_gltf(out), all_clips(model));

  const Exported source = read_glb(fox), exported = read_glb(out);
  const int keyed_node = doc.rig->clips[edited].transforms->bone_node[bone];
  auto channels = [](const Exported& f, int a, int except_node) {
    std::map<std::pair<int, std::string>, std::pair<std::string, std::string>> out;  // (node, path) -> (times, values)
    const nlohmann::json& animation = f.doc["animations"][a];
    for (const nlohmann::json& channel : animation["channels"]) {
      const int node = channel["target"]["node"];
      if (node == except_node) continue;
      const nlohmann::json& sampler = animation["samplers"][channel["sampler"].get<int>()];
      out[{node, channel["target"]["path"]}] = {view_bytes(f, sampler["input"]), view_bytes(f, sampler["output"])};
    }
    return out;
  };
  EXPECT_EQ(channels(exported, edited, keyed_node), channels(source, edited, keyed_node));
  EXPECT_EQ(exported.doc["animations"][0], source.doc["animations"][0]);
}

TEST(ExportGltfSource, WhatKinemaOwnsIsWrittenAndReadBack) {
  const std::string path = write(dressed_rig(), "owned");
  kinema::Document doc = kinema::make_document(std::make_shared<const Model>(kinema::load_gltf(path)));
  doc.state.morph_weights[0] = {0.5, 0.75};
  doc.state.skeleton[1].xzx_min = Eigen::Vector3d(-10, -20, -30);
  doc.state.skeleton[1].xzx_max = Eigen::Vector3d(10, 20, 30);
  doc.state.targets.push_back({1, Eigen::Vector3d(1, 2, 3), true});
  kinema::Track wave;
  wave.bone = 0;
  wave.interpolation = kinema::Interpolation::CatmullRom;
  wave.keys = {{0.0, Eigen::Vector3d(0, 0, 0)}, {0.5, Eigen::Vector3d(0, 40, 0)}, {1.5, Eigen::Vector3d(20, -30, 0)}};
  kinema::MorphTrack blink;
  blink.set = 0;
  blink.target = 1;
  blink.interpolation = kinema::Interpolation::Step;
  blink.keys = {{0.25, 1.0}, {1.0, 0.0}};
  doc.state.clips.push_back({"wave", 1.75, {wave}, -1, {}, {}, {blink}});
  const Model model = kinema::document_model(doc);
  const std::string out = std::filesystem::path(path).parent_path().string() + "/out.gltf";
  kinema::export_gltf(model, all_clips(model), 60.0, out, path);
  const Model back = kinema::load_gltf(out);
  EXPECT_EQ(back.morphs[0].default_weights, (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(back.skeleton[1].xzx_min, model.skeleton[1].xzx_min);
  EXPECT_EQ(back.skeleton[1].xzx_max, model.skeleton[1].xzx_max);
  ASSERT_EQ(back.ik_targets.size(), 1u);
  EXPECT_EQ(back.ik_targets[0].position, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(back.clips.size(), 2u);
  EXPECT_EQ(back.clips[1].name, "wave");
  EXPECT_DOUBLE_EQ(back.clips[1].end(), 1.75);
  expect_same_poses(model, back, all_clips(model));
  for (const double t : {0.1, 0.3, 0.99, 1.2})
    EXPECT_NEAR(kinema::morph_weights_at(back, 1, t)[0][1], kinema::morph_weights_at(model, 1, t)[0][1], 1e-6) << t;
  // The camera, the group and the other extras are still there.
  const nlohmann::json exported = nlohmann::json::parse(kinema::read_file(out));
  EXPECT_EQ(exported["cameras"][0]["name"], "shot");
  EXPECT_EQ(exported["nodes"][4]["extras"]["note"], "grouped");
  EXPECT_EQ(exported["extras"]["author"], "test");
}

TEST(ExportGltfSource, AJointStoredAsAMatrixBecomesItsTRSWhenKeyed) {
  GltfFile f = morph_chain_rig();
  f.doc["nodes"][1].erase("translation");
  f.doc["nodes"][1]["matrix"] = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1};  // 90° about z, then x + 1
  f.doc.erase("animations");
  const std::string path = write(f, "matrix");
  kinema::Document doc = kinema::make_document(std::make_shared<const Model>(kinema::load_gltf(path)));
  kinema::Track turn;
  turn.bone = 1;
  turn.keys = {{0.0, Eigen::Vector3d(0, 0, 0)}, {1.0, Eigen::Vector3d(0, 60, 0)}};
  doc.state.clips[0].tracks = {turn};
  const Model model = kinema::document_model(doc);
  const std::string out = std::filesystem::path(path).parent_path().string() + "/out.gltf";
  kinema::export_gltf(model, {0}, 60.0, out, path);
  const nlohmann::json exported = nlohmann::json::parse(kinema::read_file(out));
  EXPECT_FALSE(exported["nodes"][1].contains("matrix"));
  EXPECT_TRUE(exported["nodes"][1].contains("rotation"));
  expect_same_poses(model, kinema::load_gltf(out), {0});
}

TEST(ExportGltfSource, ASourceThatChangedSinceLoadingIsAnErrorNamingIt) {
  const std::string path = write(morph_chain_rig(), "changed");
  const Model model = kinema::load_gltf(path);
  ChainRig other;
  other.joints = 3;
  other.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  other.joint_sets = {{0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0}};
  other.weight_sets = {{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  chain_rig(other).write_gltf(path);
  const std::string out = std::filesystem::path(path).parent_path().string() + "/out.gltf";
  try {
    kinema::export_gltf(model, all_clips(model), 60.0, out, path);
    ADD_FAILURE() << "exported into a file with other bones";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("changed since"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

// glTF export: the file is valid glTF, and re-importing it with load_gltf
// plays back the original clip (tips and skinned vertices) within the
// tolerance export_gltf.h states, at every key and between samples.
#include "kinema/offline/export_gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "kinema/offline/file_io.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "kinema/runtime/transformed_tips.h"
#include "test_assets.h"

using namespace kinema;
using json = nlohmann::json;

namespace {

// The refinement tolerance export_gltf.h states, relative to the model size.
constexpr double kBetweenSamples = 2e-5;
// At sample times only float storage separates the two.
constexpr double kAtSamples = 2e-6;

double model_size(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

// Two unit bones along +x and a strip of quads around them (x = 0 .. 2,
// y = ±0.1): vertices at x < 1 follow bone 0, at x > 1 bone 1, at x = 1 half each.
Model strip_model() {
  Model m;
  m.path = "strip.json";
  m.format = "course";
  m.skeleton.resize(2);
  m.skeleton[0].name = "upper";
  m.skeleton[0].length = 1;
  m.skeleton[0].weight_index = 0;
  m.skeleton[1].name = "lower";
  m.skeleton[1].parent = 0;
  m.skeleton[1].length = 1;
  m.skeleton[1].weight_index = 1;
  m.skeleton[1].rest_T = Eigen::Translation3d(1, 0, 0);
  const int columns = 5;
  m.V.resize(2 * columns, 3);
  m.W.resize(2 * columns, 2);
  for (int c = 0; c < columns; ++c)
    for (int r = 0; r < 2; ++r) {
      const double x = 0.5 * c;
      m.V.row(2 * c + r) << x, r ? 0.1 : -0.1, 0.0;
      const double w1 = x < 1 ? 0.0 : x > 1 ? 1.0 : 0.5;
      m.W.row(2 * c + r) << 1 - w1, w1;
    }
  m.F.resize(2 * (columns - 1), 3);
  for (int c = 0; c + 1 < columns; ++c) {
    m.F.row(2 * c) << 2 * c, 2 * c + 2, 2 * c + 3;
    m.F.row(2 * c + 1) << 2 * c, 2 * c + 3, 2 * c + 1;
  }
  per_vertex_normals(m.V, m.F, m.N);
  build_compact_skin(m.skeleton, m.V, m.W, 8, m.skin);
  Clip clip;
  clip.name = "wave";
  Track track;
  track.bone = 1;
  track.keys = {{0.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d(0, 90, 0)}, {2.0, Eigen::Vector3d(30, -45, 10)}};
  clip.tracks.push_back(track);
  m.clips.push_back(clip);
  return m;
}

Model exported_and_reloaded(const Model& model, const std::vector<int>& clips, const std::string& name,
                            double fps = 60.0) {
  const std::string path = (std::filesystem::path(kinema_test::scratch_dir("ExportGltf." + name)) /
                            std::filesystem::path(name).filename())
                               .string();
  export_gltf(model, clips, fps, path, "");
  return load_gltf(path);
}

json exported_document(const Model& model, const std::vector<int>& clips) {
  GltfExportJob job;
  job.model = &model;
  job.clips = clips;
  job.Run();
  return json::parse(job.bytes);
}

// Skinned positions: dense LBS exactly as SPEC §1 for course rigs, the compact reference otherwise.
Eigen::MatrixXd skinned(const Model& model, const Skeleton& posed, const Transforms& T) {
  Eigen::MatrixXd U, NU;
  if (model.W.size() > 0)
    linear_blend_skinning(model.V, posed, T, model.W, U);
  else
    skin_reference(SkinningMethod::Lbs, model.skin, model.V, model.N, T, U, NU);
  return U;
}

struct Deviation {
  double at_keys = 0.0;     // at every key time of the clip
  double anywhere = 0.0;    // also between the export's grid samples
};

// Largest tip and vertex distance between the original's clip and the
// re-import's, relative to the original's size. Tips of the re-import are the
// original bones' rest tips carried by the re-imported pose transforms.
Deviation playback_deviation(const Model& original, int clip, const Model& reloaded, int reloaded_clip,
                             double fps = 60.0) {
  const double size = model_size(original.V);
  auto deviation_at = [&](double t) {
    Skeleton posed, reposed;
    Transforms T, R;
    pose_at(original, clip, t, posed, T);
    pose_at(reloaded, reloaded_clip, t, reposed, R);
    double worst = 0.0;
    for (size_t i = 0; i < original.skeleton.size(); ++i) {
      const Eigen::Vector3d tip = rest_tip(original.skeleton[i]);
      worst = std::max(worst, (T[i] * tip - R[i] * tip).norm());
    }
    worst = std::max(worst, (skinned(original, posed, T) - skinned(reloaded, reposed, R)).rowwise().norm().maxCoeff());
    return worst / size;
  };
  Deviation d;
  const Clip& c = original.clips[clip];
  for (const Track& track : c.tracks)
    for (const Keyframe& key : track.keys) d.at_keys = std::max(d.at_keys, deviation_at(key.first));
  if (c.transforms)
    for (const TransformChannel& channel : c.transforms->channels)
      for (const double t : channel.times) d.at_keys = std::max(d.at_keys, deviation_at(t));
  // Two times in each of the export's 1/fps grid intervals, off the dyadic
  // points its refinement may add; one time on each side checks the clamping.
  for (double t = c.start(); t < c.end(); t += 1.0 / fps)
    for (const double offset : {0.3, 0.7}) d.anywhere = std::max(d.anywhere, deviation_at(t + offset / fps));
  for (const double t : {c.start() - 0.1, c.end() + 0.1}) d.anywhere = std::max(d.anywhere, deviation_at(t));
  d.anywhere = std::max(d.anywhere, d.at_keys);
  return d;
}

// Vertex j's (bone, weight) pairs with non-zero weight, summed per bone.
std::map<int, double> influences(const CompactSkin& skin, size_t j) {
  std::map<int, double> out;
  for (int k = 0; k < skin.influences; ++k)
    if (skin.weights[j * skin.influences + k] > 0) out[skin.bones()[j * skin.influences + k]] += skin.weights[j * skin.influences + k];
  return out;
}

std::string base64_decode(const std::string& text) {
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  for (const char ch : text) {
    if (ch == '=') break;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(alphabet, ch);
    if (!at || !*at) return "<invalid base64>";
    bits = (bits << 6) | static_cast<std::uint32_t>(at - alphabet);
    if ((count += 6) >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xff));
    }
  }
  return out;
}

void expect_reimport_plays_back(const Model& original, int clip, const std::string& name) {
  const Model reloaded = exported_and_reloaded(original, {clip}, name);
  ASSERT_EQ(reloaded.clips.size(), 1u);
  ASSERT_EQ(reloaded.skeleton.size(), original.skeleton.size());
  const Deviation d = playback_deviation(original, clip, reloaded, 0);
  std::cout << name << ": deviation relative to model size: at keys " << d.at_keys << ", anywhere " << d.anywhere
            << "\n";
  EXPECT_LT(d.at_keys, kAtSamples);
  EXPECT_LT(d.anywhere, kBetweenSamples);
}

}  // namespace

TEST(ExportGltf, ReimportedStripPlaysBackTheClip) {
  expect_reimport_plays_back(strip_model(), 0, "strip.gltf");
}

TEST(ExportGltf, ReimportedDefaultFigurePlaysBackItsClip) {
  const Model figure = load_course_rig(kinema_test::source_path("assets/default/figure.json"));
  ASSERT_FALSE(figure.clips.empty());
  expect_reimport_plays_back(figure, 0, "figure.gltf");
}

TEST(ExportGltf, ReimportedRobotArmPlaysBackItsClip) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  expect_reimport_plays_back(load_course_rig(path), 0, "robot-arm.gltf");
}

TEST(ExportGltf, ReimportedGltfFoxPlaysBackEveryClip) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  const Model fox = load_gltf(path);
  ASSERT_EQ(fox.clips.size(), 3u);
  const Model reloaded = exported_and_reloaded(fox, {0, 1, 2}, "fox.glb");
  ASSERT_EQ(reloaded.clips.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(reloaded.clips[c].name, fox.clips[c].name);
    const Deviation d = playback_deviation(fox, c, reloaded, c);
    std::cout << "Fox clip " << fox.clips[c].name << ": at keys " << d.at_keys << ", anywhere " << d.anywhere << "\n";
    EXPECT_LT(d.at_keys, kAtSamples) << fox.clips[c].name;
    EXPECT_LT(d.anywhere, kBetweenSamples) << fox.clips[c].name;
  }
}

TEST(ExportGltf, ReimportedMeshKeepsVertexOrderAndTriangles) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const Model arm = load_course_rig(path);
  const Model reloaded = exported_and_reloaded(arm, {}, "arm-mesh.gltf");
  ASSERT_EQ(reloaded.V.rows(), arm.V.rows());
  EXPECT_EQ(reloaded.F, arm.F);
  // Positions are stored as floats: within float rounding of the model size.
  EXPECT_LT((reloaded.V - arm.V).cwiseAbs().maxCoeff(), 1e-6 * model_size(arm.V));
}

TEST(ExportGltf, ReimportedWeightsEqualTheOriginals) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  const Model arm = load_course_rig(path);
  const Model reloaded = exported_and_reloaded(arm, {}, "arm-weights.gltf");
  ASSERT_EQ(reloaded.skin.vertex_count(), arm.skin.vertex_count());
  EXPECT_EQ(reloaded.renormalised_vertices, 0);
  for (size_t j = 0; j < arm.skin.vertex_count(); ++j) {
    const auto a = influences(arm.skin, j), b = influences(reloaded.skin, j);
    ASSERT_EQ(a.size(), b.size()) << "vertex " << j;
    for (const auto& [bone, weight] : a) EXPECT_NEAR(b.at(bone), weight, 1e-6) << "vertex " << j;
  }
}

TEST(ExportGltf, MoreThanFourInfluencesUseASecondSet) {
  Model m = strip_model();
  m.skeleton.resize(6, m.skeleton[1]);
  for (int i = 2; i < 6; ++i) m.skeleton[i].weight_index = i;
  m.W = Eigen::MatrixXd::Constant(m.V.rows(), 6, 1.0 / 6.0);
  build_compact_skin(m.skeleton, m.V, m.W, 8, m.skin);
  const json document = exported_document(m, {});
  const json& attributes = document["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_TRUE(attributes.contains("JOINTS_1"));
  EXPECT_TRUE(attributes.contains("WEIGHTS_1"));
  const Model reloaded = exported_and_reloaded(m, {}, "six.gltf");
  for (int bone = 0; bone < 6; ++bone) EXPECT_NEAR(influences(reloaded.skin, 3).at(bone), 1.0 / 6.0, 1e-6);
}

TEST(ExportGltf, UnweightedVertexStaysAtRestAfterReimport) {
  Model m = strip_model();
  m.W.row(0).setZero();
  build_compact_skin(m.skeleton, m.V, m.W, 8, m.skin);
  const Model reloaded = exported_and_reloaded(m, {0}, "unweighted.gltf");
  // The extra, never-moving root joint becomes a bone of its own.
  ASSERT_EQ(reloaded.skeleton.size(), 3u);
  Skeleton posed;
  Transforms T;
  pose_at(reloaded, 0, 1.5, posed, T);
  const Eigen::MatrixXd U = skinned(reloaded, posed, T);
  EXPECT_LT((U.row(0) - m.V.row(0)).norm(), 1e-6);
}

TEST(ExportGltf, StepTrackStaysAStep) {
  Model m = strip_model();
  m.clips[0].tracks[0].interpolation = Interpolation::Step;
  const Model reloaded = exported_and_reloaded(m, {0}, "step.gltf");
  // Just before t = 1 the bone still holds its first key (rest); at t = 1 it is bent 90°.
  Skeleton posed;
  Transforms T;
  pose_at(reloaded, 0, 0.999, posed, T);
  EXPECT_LT((T[1] * Eigen::Vector3d(2, 0, 0) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-5);
  pose_at(reloaded, 0, 1.0, posed, T);
  EXPECT_LT((T[1] * Eigen::Vector3d(2, 0, 0) - Eigen::Vector3d(1, 1, 0)).norm(), 1e-5);
}

TEST(ExportGltf, BinaryAndTextFilesReimportAlike) {
  const Model m = strip_model();
  const Model text = exported_and_reloaded(m, {0}, "alike.gltf");
  const Model binary = exported_and_reloaded(m, {0}, "alike.glb");
  EXPECT_EQ(text.V, binary.V);
  Skeleton a, b;
  Transforms Ta, Tb;
  pose_at(text, 0, 1.3, a, Ta);
  pose_at(binary, 0, 1.3, b, Tb);
  EXPECT_TRUE(Ta[1].isApprox(Tb[1], 1e-12));
}

TEST(ExportGltf, CourseClipWritesOnlyRotationChannelsForTrackedBones) {
  const json document = exported_document(strip_model(), {0});
  const json& channels = document["animations"][0]["channels"];
  ASSERT_EQ(channels.size(), 1u);
  EXPECT_EQ(channels[0]["target"]["node"], 1);
  EXPECT_EQ(channels[0]["target"]["path"], "rotation");
  EXPECT_EQ(document["animations"][0]["samplers"][0]["interpolation"], "LINEAR");
  EXPECT_EQ(document["animations"][0]["name"], "wave");
}

TEST(ExportGltf, RotationSamplesAreSignContinuousUnitQuaternions) {
  // Bone 1 spins a full turn of twist: the quaternion's sign flips half-way
  // unless the export keeps neighbours on the same side.
  Model m = strip_model();
  m.clips[0].tracks[0].keys = {{0.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d(360, 0, 0)}};
  m.clips[0].tracks[0].interpolation = Interpolation::Linear;
  GltfExportJob job;
  job.model = &m;
  job.clips = {0};
  job.Run();
  const json document = json::parse(job.bytes);
  const std::string bin = base64_decode(document["buffers"][0]["uri"].get<std::string>().substr(37));
  const json& accessor = document["accessors"][document["animations"][0]["samplers"][0]["output"].get<int>()];
  const json& view = document["bufferViews"][accessor["bufferView"].get<int>()];
  const size_t count = accessor["count"];
  std::vector<float> q(4 * count);
  std::memcpy(q.data(), bin.data() + view["byteOffset"].get<size_t>(), q.size() * sizeof(float));
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Vector4f a = Eigen::Map<Eigen::Vector4f>(q.data() + 4 * k);
    EXPECT_NEAR(a.norm(), 1.0f, 1e-6f) << "sample " << k;
    if (k == 0) continue;
    EXPECT_GT(a.dot(Eigen::Map<Eigen::Vector4f>(q.data() + 4 * (k - 1))), 0.0f) << "sample " << k;
  }
  // Every 1/60 s at least: 61 samples over the second.
  EXPECT_GE(count, 61u);
  EXPECT_EQ(job.samples, count);
}

TEST(ExportGltf, BufferLengthAccessorBoundsAndViewsAreExact) {
  const Model m = strip_model();
  const json document = exported_document(m, {0});
  EXPECT_EQ(document["asset"]["version"], "2.0");
  const std::string uri = document["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_EQ(uri.rfind(prefix, 0), 0u);
  const std::string bin = base64_decode(uri.substr(prefix.size()));
  EXPECT_EQ(bin.size(), document["buffers"][0]["byteLength"].get<size_t>());
  for (const json& view : document["bufferViews"])
    EXPECT_LE(view["byteOffset"].get<size_t>() + view["byteLength"].get<size_t>(), bin.size());
  const std::map<int, size_t> component_bytes = {{5126, 4}, {5125, 4}, {5123, 2}};
  const std::map<std::string, size_t> type_width = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
  for (const json& accessor : document["accessors"]) {
    const json& view = document["bufferViews"][accessor["bufferView"].get<int>()];
    EXPECT_EQ(view["byteLength"].get<size_t>(), accessor["count"].get<size_t>() *
                                                    type_width.at(accessor["type"]) *
                                                    component_bytes.at(accessor["componentType"]));
    EXPECT_EQ(view["byteOffset"].get<size_t>() % 4, 0u);
  }
  // POSITION bounds are the rest mesh's bounding box (x 0..2, y ±0.1, z 0).
  const json& position = document["accessors"][document["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(position["min"], json::array({0.0, double(-0.1f), 0.0}));
  EXPECT_EQ(position["max"], json::array({2.0, double(0.1f), 0.0}));
  // Animation input bounds are the clip's range.
  const json& input = document["accessors"][document["animations"][0]["samplers"][0]["input"].get<int>()];
  EXPECT_EQ(input["min"], json::array({0.0}));
  EXPECT_EQ(input["max"], json::array({2.0}));
}

TEST(ExportGltf, GlbHasTheBinaryLayout) {
  GltfExportJob job;
  const Model m = strip_model();
  job.model = &m;
  job.binary = true;
  job.Run();
  ASSERT_GE(job.bytes.size(), 28u);
  EXPECT_EQ(job.bytes.substr(0, 4), "glTF");
  std::uint32_t version, length, json_length;
  std::memcpy(&version, job.bytes.data() + 4, 4);
  std::memcpy(&length, job.bytes.data() + 8, 4);
  std::memcpy(&json_length, job.bytes.data() + 12, 4);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(length, job.bytes.size());
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(job.bytes.substr(16, 4), "JSON");
  EXPECT_EQ(job.bytes.substr(20 + json_length + 4, 4), std::string("BIN\0", 4));
}

TEST(ExportGltf, WritesNothingWhenTheFolderIsMissing) {
  const std::string dir = kinema_test::scratch_dir("ExportGltf.MissingFolder");
  EXPECT_THROW(export_gltf(strip_model(), {0}, 60, dir + "/nowhere/out.gltf", ""), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

// Validate(): one test per rejection rule.

namespace {

void expect_rejected(const Model& m, std::vector<int> clips = {}, double fps = 60.0) {
  GltfExportJob job;
  job.model = &m;
  job.clips = std::move(clips);
  job.fps = fps;
  EXPECT_THROW(job.Validate(), Error);
  EXPECT_THROW(job.Run(), Error);
  EXPECT_TRUE(job.bytes.empty());
}

}  // namespace

TEST(ExportGltfValidate, AcceptsTheStrip) {
  GltfExportJob job;
  const Model m = strip_model();
  job.model = &m;
  job.clips = {0};
  EXPECT_NO_THROW(job.Validate());
}

TEST(ExportGltfValidate, RejectsNullModel) {
  GltfExportJob job;
  EXPECT_THROW(job.Validate(), Error);
}

TEST(ExportGltfValidate, RejectsNoBones) {
  Model m = strip_model();
  m.skeleton.clear();
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsParentCycle) {
  Model m = strip_model();
  m.skeleton[0].parent = 1;
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsSingularRestFrame) {
  Model m = strip_model();
  m.skeleton[1].rest_T.linear().setZero();
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsNoVertices) {
  Model m = strip_model();
  m.V.resize(0, 3);
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsNonFinitePosition) {
  Model m = strip_model();
  m.V(2, 1) = std::nan("");
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsTriangleIndexOutOfRange) {
  Model m = strip_model();
  m.F(0, 2) = static_cast<int>(m.V.rows());
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsNoTriangles) {
  Model m = strip_model();
  m.F.resize(0, 3);
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsNormalsOfTheWrongSize) {
  Model m = strip_model();
  m.N.conservativeResize(3, 3);
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsSkinForAnotherVertexCount) {
  Model m = strip_model();
  m.skin.set_bones(std::vector<std::uint16_t>(m.skin.influences * 3, 0));
  m.skin.weights.resize(m.skin.influences * 3);
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsInfluenceCountOutOfRange) {
  Model m = strip_model();
  m.skin.influences = 0;
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsInfluenceOnAMissingBone) {
  Model m = strip_model();
  std::vector<std::uint16_t> bones = m.skin.bones();
  bones[0] = 3;  // #bones is 2; 2 itself is the identity slot
  m.skin.set_bones(bones);
  expect_rejected(m);
}

TEST(ExportGltfValidate, RejectsFpsOutOfRange) {
  expect_rejected(strip_model(), {0}, 0.5);
  expect_rejected(strip_model(), {0}, 1001);
  expect_rejected(strip_model(), {0}, std::nan(""));
}

TEST(ExportGltfValidate, RejectsClipOutOfRange) {
  expect_rejected(strip_model(), {1});
  expect_rejected(strip_model(), {-1});
}

TEST(ExportGltfValidate, RejectsClipListedTwice) {
  expect_rejected(strip_model(), {0, 0});
}

TEST(ExportGltfValidate, RejectsTrackOnAMissingBone) {
  Model m = strip_model();
  m.clips[0].tracks[0].bone = 2;
  expect_rejected(m, {0});
}

// An animation for fewer bones is one of bones added in Kinema after the file's (skeleton editing).
TEST(ExportGltfValidate, RejectsTransformClipForMoreBonesOrNotPrepared) {
  Model m = strip_model();
  auto animation = std::make_shared<TransformAnimation>();
  animation->bone_node.assign(m.skeleton.size() + 1, 0);
  m.clips[0].transforms = animation;
  expect_rejected(m, {0});
  animation->bone_node = {0};
  expect_rejected(m, {0});
}

TEST(ExportGltfValidate, RejectsClipNeedingTooManySamples) {
  Model m = strip_model();
  m.clips[0].tracks[0].keys.back().first = 1e5;  // 1e5 s × 60 fps > 1e6 samples
  expect_rejected(m, {0});
}

TEST(ExportGltfValidate, RejectsGarbageKeyTimes) {
  Model m = strip_model();
  m.clips[0].tracks[0].keys.back().first = std::numeric_limits<double>::infinity();
  expect_rejected(m, {0});
}

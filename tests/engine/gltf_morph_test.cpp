// glTF morph targets: loaded sparsely with their names and default weights,
// animated by weights channels (LINEAR, STEP, CUBICSPLINE), applied before
// the skin on skinned meshes and rigid parts alike, and kept by export.
// Expected poses come from gltf_morph_rigs.h's reference, which reads the
// file's JSON and bytes on its own.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/gltf_morph_rigs.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/morph_job.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

std::string write(const GltfFile& f, const std::string& name) {
  const std::string path = kinema_test::scratch_dir("gltf_morph_" + name) + "/rig.gltf";
  f.write_gltf(path);
  return path;
}

// The model's vertices at time t of clip 0 (-1: rest): morphed in double, then skinned.


void expect_rejected(const GltfFile& f, const std::string& name, const std::string& fragment) {
  try {
    kinema::load_gltf(write(f, name));
    ADD_FAILURE() << "expected an error containing \"" << fragment << "\"";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(GltfMorph, TargetsLoadWithNamesDefaultsAndOnlyTheVerticesTheyMove) {
  const kinema::Model model = kinema::load_gltf(write(morph_chain_rig(), "load"));
  ASSERT_EQ(model.morphs.size(), 1u);
  const kinema::MorphSet& set = model.morphs[0];
  EXPECT_EQ(set.name, "face");
  EXPECT_EQ(set.node, 2);
  EXPECT_EQ(set.first_vertex, 0);
  EXPECT_EQ(set.vertex_count, 6);
  ASSERT_EQ(set.targets.size(), 2u);
  EXPECT_EQ(set.targets[0].name, "smile");
  EXPECT_EQ(set.targets[1].name, "blink");
  EXPECT_EQ(set.default_weights, (std::vector<double>{0.25, 0.0}));
  // smile moves vertex 1 of each primitive (model vertices 1 and 4), blink vertex 5.
  EXPECT_EQ(set.targets[0].vertices, (std::vector<int>{1, 4}));
  EXPECT_EQ(set.targets[1].vertices, (std::vector<int>{5}));
  EXPECT_EQ(set.targets[0].position_deltas.row(1), Eigen::RowVector3d(0, 0.5, 0.25));
  EXPECT_EQ(set.targets[0].normal_deltas.row(0), Eigen::RowVector3d(0.5, 0, 0));
  EXPECT_EQ(set.targets[1].normal_deltas.rows(), 0);
  EXPECT_DOUBLE_EQ(kinema::largest_delta(set.targets[1]), std::sqrt(1.25));
  ASSERT_EQ(model.clips.size(), 1u);
  ASSERT_EQ(model.clips[0].morph_channels.size(), 1u);
  EXPECT_EQ(model.clips[0].morph_channels[0].set, 0);
  EXPECT_DOUBLE_EQ(model.clips[0].duration(), 2.0);
}

TEST(GltfMorph, NodeWeightsOverrideMeshWeights) {
  GltfFile f = morph_chain_rig();
  f.doc["nodes"][2]["weights"] = {0.5, 0.75};
  const kinema::Model model = kinema::load_gltf(write(f, "node_weights"));
  EXPECT_EQ(model.morphs[0].default_weights, (std::vector<double>{0.5, 0.75}));
}

TEST(GltfMorph, ALinearWeightsChannelPosesAsTheReferenceBeforeTheSkin) {
  const GltfFile f = morph_chain_rig();
  const std::string path = write(f, "linear");
  const kinema::Model model = kinema::load_gltf(path);
  const ReferenceGltf reference(path);
  for (const double t : {0.0, 0.3, 1.0, 1.5, 2.0, 3.0})
    EXPECT_LT(largest_difference(kinema_posed(model, 0, t), reference_posed(reference, 0, t)), 1e-12) << "t = " << t;
  // At 1 s the weights are (1, 0.5): the morph moves vertex 4 by (0, 0.5, 0.25) before the hand turns it.
  const Eigen::MatrixXd at_one = kinema_posed(model, 0, 1.0), at_zero = kinema_posed(model, 0, 0.0);
  EXPECT_GT((at_one.row(4) - at_zero.row(4)).norm(), 0.3);
}

TEST(GltfMorph, WithoutAClipTheDefaultWeightsApply) {
  const std::string path = write(morph_chain_rig(), "defaults");
  const kinema::Model model = kinema::load_gltf(path);
  EXPECT_LT(largest_difference(kinema_posed(model, -1, 0.0), reference_posed(ReferenceGltf(path), -1, 0.0)), 1e-12);
  // smile at 0.25 lifts vertex 1 by 0.0625.
  EXPECT_NEAR(kinema_posed(model, -1, 0.0)(1, 1), 0.0625, 1e-12);
}

TEST(GltfMorph, StepAndCubicSplineChannelsMoveARigidPartAsTheReference) {
  for (const std::string interpolation : {"STEP", "CUBICSPLINE"}) {
    const std::string path = write(morph_prop_rig(interpolation), interpolation);
    const kinema::Model model = kinema::load_gltf(path);
    ASSERT_EQ(model.rigid_parts.size(), 1u);
    const ReferenceGltf reference(path);
    for (const double t : {0.0, 0.5, 0.999, 1.0, 1.25, 2.0})
      EXPECT_LT(largest_difference(kinema_posed(model, 0, t), reference_posed(reference, 0, t)), 1e-12)
          << interpolation << " at t = " << t;
  }
  // By hand: the CUBICSPLINE weight at 1 s is h00·0 + 2·h10·1 + h01·1 + 2·h11·(-1) with s = 1/2:
  // 2·0.125 + 0.5 + 2·0.125 = 1.0; the node scales by 2, so vertex 2 rises by 2 along z.
  const kinema::Model cubic = kinema::load_gltf(write(morph_prop_rig("CUBICSPLINE"), "cubic_by_hand"));
  EXPECT_NEAR(kinema::morph_weights_at(cubic, 0, 1.0)[0][0], 1.0, 1e-12);
  EXPECT_NEAR(kinema_posed(cubic, 0, 1.0)(2, 2), 2.0, 1e-12);
}

TEST(GltfMorph, ASparseTargetAccessorGivesTheSameDeltasAsADenseOne) {
  GltfFile f = morph_chain_rig();
  // blink of primitive 1 as a sparse accessor with no buffer view: vertex 2 only.
  const int indices = f.add_view(bytes_of(std::vector<std::uint16_t>{2, 0}));
  const int values = f.add_view(bytes_of(std::vector<float>{-0.5f, 0, 1}));
  f.doc["accessors"].push_back({{"componentType", kFloat},
                                {"type", "VEC3"},
                                {"count", 3},
                                {"sparse",
                                 {{"count", 1},
                                  {"indices", {{"bufferView", indices}, {"componentType", kUnsignedShort}}},
                                  {"values", {{"bufferView", values}}}}}});
  f.doc["meshes"][0]["primitives"][1]["targets"][1]["POSITION"] = f.doc["accessors"].size() - 1;
  const kinema::Model sparse = kinema::load_gltf(write(f, "sparse"));
  const kinema::Model dense = kinema::load_gltf(write(morph_chain_rig(), "dense"));
  EXPECT_EQ(sparse.morphs[0].targets[1].vertices, dense.morphs[0].targets[1].vertices);
  EXPECT_EQ(sparse.morphs[0].targets[1].position_deltas, dense.morphs[0].targets[1].position_deltas);
}

TEST(GltfMorph, TheFloatMorphJobMatchesTheDoubleReference) {
  const kinema::Model model = kinema::load_gltf(write(morph_chain_rig(), "job"));
  const kinema::MorphWeights weights = {{0.7, -0.3}};
  Eigen::MatrixXd V, N;
  kinema::morph_mesh(model.morphs, weights, model.V, model.N, V, N);
  const kinema::CompactMorphs compact = kinema::build_compact_morphs(model.morphs, model.V.rows());
  std::vector<float> rest(3 * model.V.rows()), rest_normals(3 * model.V.rows());
  for (Eigen::Index j = 0; j < model.V.rows(); ++j)
    for (int c = 0; c < 3; ++c) rest[3 * j + c] = float(model.V(j, c)), rest_normals[3 * j + c] = float(model.N(j, c));
  const std::vector<float> flat = kinema::flat_morph_weights(weights);
  std::vector<float> positions(rest.size()), normals(rest.size());
  kinema::MorphJob job;
  job.morphs = &compact;
  job.weights = flat.data();
  job.rest_positions = rest.data();
  job.rest_normals = rest_normals.data();
  job.vertex_count = model.V.rows();
  job.positions = positions.data();
  job.normals = normals.data();
  job.Run();
  for (Eigen::Index j = 0; j < model.V.rows(); ++j) {
    const Eigen::Vector3d p(positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]);
    const Eigen::Vector3d n(normals[3 * j], normals[3 * j + 1], normals[3 * j + 2]);
    EXPECT_LT((p - V.row(j).transpose()).norm(), 1e-6) << j;
    EXPECT_LT((n.normalized() - N.row(j).transpose()).norm(), 1e-6) << j;
  }
}

TEST(GltfMorph, TheMorphJobRejectsMorphsBuiltForAnotherMesh) {
  const kinema::Model model = kinema::load_gltf(write(morph_chain_rig(), "job_invalid"));
  const kinema::CompactMorphs compact = kinema::build_compact_morphs(model.morphs, 5);
  std::vector<float> buffer(18, 1.0f), out(18, -1.0f), weights = {1.0f, 1.0f};
  kinema::MorphJob job;
  job.morphs = &compact;
  job.weights = weights.data();
  job.rest_positions = buffer.data();
  job.vertex_count = 6;
  job.positions = out.data();
  EXPECT_THROW(job.Run(), kinema::Error);
  EXPECT_EQ(out, std::vector<float>(18, -1.0f));  // nothing written
  job.vertex_count = 5;
  job.rest_normals = buffer.data();  // normals in without an output
  EXPECT_THROW(job.Validate(), kinema::Error);
}

TEST(GltfMorph, RejectsMalformedTargetsAndChannels) {
  {
    GltfFile f = morph_chain_rig();
    f.doc["meshes"][0]["primitives"][1]["targets"].erase(1);
    expect_rejected(f, "count", "morph targets, but primitive 0 has 2");
  }
  {
    GltfFile f = morph_chain_rig();
    f.doc["meshes"][0]["extras"]["targetNames"] = {"only one"};
    expect_rejected(f, "names", "targetNames");
  }
  {
    GltfFile f = morph_chain_rig();
    f.doc["meshes"][0]["weights"] = {0.5};
    expect_rejected(f, "weights", "1 weights for 2 morph targets");
  }
  {
    GltfFile f = morph_chain_rig();
    f.doc["meshes"][0]["primitives"][0]["targets"][0]["TEXCOORD_0"] = 0;
    expect_rejected(f, "attribute", "not a morph target attribute");
  }
  {
    GltfFile f = morph_chain_rig();
    f.doc["meshes"][0]["primitives"][0]["targets"][0]["POSITION"] = f.floats({0, 0, 0}, "VEC3", 3);
    expect_rejected(f, "delta_count", "1 deltas for 3 vertices");
  }
  {
    GltfFile f = morph_chain_rig();
    json& animation = f.doc["animations"][0];
    animation["samplers"].back()["output"] = f.floats({0, 0, 1, 0.5f, 0.2f}, "SCALAR", 1);
    expect_rejected(f, "channel_count", "5 weights for 3 key times and 2 morph targets");
  }
  {
    GltfFile f = morph_chain_rig();
    f.doc["animations"][0]["channels"].back()["target"]["node"] = 0;
    expect_rejected(f, "no_targets", "whose mesh has no morph targets");
  }
}

TEST(GltfMorph, RefusesTargetsThatShareAccessorsBeyondWhatTheBuffersHold) {
  // Thousands of targets naming one small accessor would keep far more deltas
  // than the file stores: a small file must not make Kinema allocate without bound.
  GltfFile f = morph_chain_rig();
  for (json& primitive : f.doc["meshes"][0]["primitives"]) {
    const json smile = primitive["targets"][0];
    primitive["targets"] = json::array();
    for (int t = 0; t < 5000; ++t) primitive["targets"].push_back(smile);
  }
  f.doc["meshes"][0].erase("weights");
  f.doc["meshes"][0].erase("extras");
  f.doc.erase("animations");
  expect_rejected(f, "shared", "more than the file's buffers could describe");
}

TEST(GltfMorph, ExportKeepsTargetsNamesDefaultsAndTheWeightsChannel) {
  const kinema::Model model = kinema::load_gltf(write(morph_chain_rig(), "export_source"));
  const std::string out = kinema_test::scratch_dir("gltf_morph_export") + "/out.gltf";
  kinema::export_gltf(model, {0}, 60.0, out, "");
  const kinema::Model back = kinema::load_gltf(out);
  ASSERT_EQ(back.morphs.size(), 1u);
  EXPECT_EQ(back.morphs[0].name, "face");
  ASSERT_EQ(back.morphs[0].targets.size(), 2u);
  EXPECT_EQ(back.morphs[0].targets[0].name, "smile");
  EXPECT_EQ(back.morphs[0].targets[1].name, "blink");
  EXPECT_EQ(back.morphs[0].default_weights, model.morphs[0].default_weights);
  ASSERT_EQ(back.clips.size(), 1u);
  ASSERT_EQ(back.clips[0].morph_channels.size(), 1u);
  const double size = (model.V.colwise().maxCoeff() - model.V.colwise().minCoeff()).norm();
  for (double t = 0.0; t <= 2.0; t += 0.05) {
    EXPECT_LT((kinema_posed(back, 0, t) - kinema_posed(model, 0, t)).rowwise().norm().maxCoeff(), 1e-6 * size) << "t = " << t;
    EXPECT_EQ(kinema::morph_weights_at(back, 0, t), kinema::morph_weights_at(model, 0, t)) << "t = " << t;
  }
}

TEST(GltfMorph, ExportKeepsARigidPartsTargetsInItsNodesSpace) {
  const kinema::Model model = kinema::load_gltf(write(morph_prop_rig("CUBICSPLINE"), "export_prop"));
  const std::string out = kinema_test::scratch_dir("gltf_morph_export_prop") + "/out.glb";
  kinema::export_gltf(model, {0}, 60.0, out, "");
  const kinema::Model back = kinema::load_gltf(out);
  ASSERT_EQ(back.morphs.size(), 1u);
  for (double t = 0.0; t <= 2.0; t += 0.1)
    EXPECT_LT((kinema_posed(back, 0, t) - kinema_posed(model, 0, t)).rowwise().norm().maxCoeff(), 1e-6) << "t = " << t;
}

// glTF skinning precision (SPEC §4): the pose `kinema pose` computes (CPU,
// skin_reference on the compact skin) and the compute shader's, against a
// double-precision evaluation of the file itself (gltf_test_file.h), within
// 1e-6 of the model size: on every shared sample and on a synthetic rig with
// tiny weights on distant joints and binds far from the origin, which a rule
// dropping weights relative to a vertex's largest would get wrong.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>

#include "engine/gltf_test_file.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace gltf_test;

namespace {

// An armature away from the origin (node 0 at (400, -250, 150)); joints 0..7
// a chain along +x, 50 apart; joints 8..11 hang 3000 to 3500 away from the
// mesh, children of joint 0; every other vertex gives each of them a weight
// of 5e-5 to 9e-5 (below 1e-4 of its largest). Inverse bind matrices are the
// inverse bind globals, so their translations are in the thousands. One
// animation turns every joint, the distant ones included.
GltfFile far_rig() {
  GltfFile f;
  json nodes = json::array();
  const Eigen::Vector3d armature(400, -250, 150);
  json root = {{"name", "armature"}, {"translation", {armature.x(), armature.y(), armature.z()}}, {"children", {1}}};
  nodes.push_back(root);
  std::vector<Eigen::Vector3d> bind;  // joint k's bind position
  for (int k = 0; k < 8; ++k) {
    json node = {{"name", "chain" + std::to_string(k)}};
    if (k > 0) node["translation"] = {50.0, 0.0, 0.0};
    json children = json::array();
    if (k + 1 < 8) children.push_back(k + 2);
    if (k == 0) children.insert(children.end(), {9, 10, 11, 12});
    node["children"] = children;
    nodes.push_back(node);
    bind.push_back(armature + Eigen::Vector3d(50.0 * k, 0, 0));
  }
  const std::vector<Eigen::Vector3d> distant = {{0, 3000, 0}, {0, -3000, 0}, {0, 0, 3000}, {2500, 2500, 0}};
  for (std::size_t m = 0; m < distant.size(); ++m) {
    nodes.push_back({{"name", "distant" + std::to_string(m)}, {"translation", {distant[m].x(), distant[m].y(), distant[m].z()}}});
    bind.push_back(armature + distant[m]);
  }
  std::vector<float> ibm;
  for (const Eigen::Vector3d& b : bind) {
    const std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(-b.x()), float(-b.y()), float(-b.z()), 1};
    ibm.insert(ibm.end(), m.begin(), m.end());
  }
  // A tube around the chain: 15 rings of 8 vertices, radius 20.
  std::vector<float> positions, weights0, weights1;
  std::vector<std::uint8_t> joints0, joints1;
  std::vector<std::uint32_t> indices;
  const int rings = 15, around = 8;
  for (int r = 0; r < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const double x = 25.0 * r, angle = 2 * M_PI * a / around;
      const Eigen::Vector3d p = armature + Eigen::Vector3d(x, 20 * std::cos(angle), 20 * std::sin(angle));
      positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
      const int s = std::min(6, static_cast<int>(x / 50.0));
      const double t = x / 50.0 - s;
      joints0.insert(joints0.end(), {std::uint8_t(s), std::uint8_t(s + 1), 0, 0});
      weights0.insert(weights0.end(), {float(1 - t), float(t), 0.0f, 0.0f});
      joints1.insert(joints1.end(), {8, 9, 10, 11});
      const bool tiny = (r * around + a) % 2 == 0;
      weights1.insert(weights1.end(), {tiny ? 5e-5f : 0.0f, tiny ? 7e-5f : 0.0f, tiny ? 9e-5f : 0.0f, tiny ? 6e-5f : 0.0f});
    }
  for (int r = 0; r + 1 < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const std::uint32_t i = r * around + a, j = r * around + (a + 1) % around;
      indices.insert(indices.end(), {i, j, j + around, i, j + around, i + around});
    }
  const std::size_t v = positions.size() / 3;
  json attributes = {{"POSITION", f.floats(positions, "VEC3", 3)},
                     {"JOINTS_0", f.add_accessor(bytes_of(joints0), kUnsignedByte, "VEC4", v)},
                     {"WEIGHTS_0", f.floats(weights0, "VEC4", 4)},
                     {"JOINTS_1", f.add_accessor(bytes_of(joints1), kUnsignedByte, "VEC4", v)},
                     {"WEIGHTS_1", f.floats(weights1, "VEC4", 4)}};
  const int index_accessor = f.add_accessor(bytes_of(indices), kUnsignedInt, "SCALAR", indices.size());
  nodes.push_back({{"mesh", 0}, {"skin", 0}});
  f.doc["nodes"] = nodes;
  f.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", attributes}, {"indices", index_accessor}}})}}});
  json joints = json::array();
  for (int k = 1; k <= 12; ++k) joints.push_back(k);
  f.doc["skins"] = json::array({{{"joints", joints}, {"inverseBindMatrices", f.floats(ibm, "MAT4", 16)}}});
  f.doc["scenes"] = json::array({{{"nodes", {0, 13}}}});
  for (int node = 1; node <= 12; ++node) {
    const Eigen::Vector3d axis = Eigen::Vector3d(node % 3 == 0, node % 3 == 1, 1.0).normalized();
    const Eigen::Quaterniond q(Eigen::AngleAxisd((node <= 8 ? 30.0 : 20.0) * M_PI / 180, axis));
    add_channel(f, node, "rotation", "LINEAR", {0.0f, 1.0f},
                {0, 0, 0, 1, float(q.x()), float(q.y()), float(q.z()), float(q.w())});
  }
  return f;
}

class GltfPrecision : public ::testing::Test {
 protected:
  void SetUp() override {
    kinema::gpu::ContextOptions options;
    options.validation = true;
    context = std::make_unique<kinema::gpu::Context>(options);
    counter = context->validation_counter();
  }
  void TearDown() override {
    context.reset();
    EXPECT_EQ(*counter, 0) << "the validation layer reported problems (see stderr)";
  }

  // The largest CPU and GPU errors over the clips and times, as fractions of
  // the rest mesh's bounding-box diagonal; each must be within 1e-6.
  void expect_exact(const std::string& path, const std::vector<double>& times) {
    const kinema::Model model = kinema::load_gltf(path);
    const ReferenceGltf reference(path);
    kinema::gpu::GpuSkinner skinner(*context);
    skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
    double cpu_worst = 0.0, gpu_worst = 0.0;
    for (std::size_t clip = 0; clip < model.clips.size(); ++clip)
      for (const double t : times) {
        const std::vector<Eigen::Vector3d> expected = reference.skinned(static_cast<int>(clip), t);
        ASSERT_EQ(expected.size(), static_cast<std::size_t>(model.V.rows()));
        kinema::Skeleton posed;
        kinema::Transforms T;
        kinema::pose_at(model, static_cast<int>(clip), t, posed, T);
        Eigen::MatrixXd U, NU;
        kinema::skin_reference(kinema::SkinningMethod::Lbs, model.skin, model.V, model.N, T, U, NU);
        skinner.skin(T);
        std::vector<float> positions, normals;
        skinner.read_back(positions, normals);
        for (std::size_t j = 0; j < expected.size(); ++j) {
          cpu_worst = std::max(cpu_worst, (U.row(j).transpose() - expected[j]).norm());
          const Eigen::Vector3d gpu(positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]);
          gpu_worst = std::max(gpu_worst, (gpu - expected[j]).norm());
        }
      }
    const double size = model.skin.size;
    RecordProperty("cpu_error_of_size", std::to_string(cpu_worst / size));
    RecordProperty("gpu_error_of_size", std::to_string(gpu_worst / size));
    std::cout << path << ": cpu " << cpu_worst / size << ", gpu " << gpu_worst / size << " of the size\n";
    EXPECT_LE(cpu_worst, 1e-6 * size) << path;
    EXPECT_LE(gpu_worst, 1e-6 * size) << path;
  }

  std::unique_ptr<kinema::gpu::Context> context;
  std::shared_ptr<const std::atomic<int>> counter;
};

}  // namespace

TEST_F(GltfPrecision, TinyWeightsOnDistantJointsAndFarBindsStayWithinAMillionthOfTheSize) {
  const std::string path = kinema_test::scratch_dir("gltf_precision_far") + "/far.gltf";
  far_rig().write_gltf(path);
  const kinema::Model model = kinema::load_gltf(path);
  EXPECT_EQ(model.skin.kept_influences, 6) << "the four tiny weights are kept";
  expect_exact(path, {0.0, 0.37, 0.81, 1.0});
}

TEST_F(GltfPrecision, FoxIsWithinAMillionthOfTheSize) {
  REQUIRE_SHARED_ASSET(path, "gltf/Fox/Fox.glb");
  expect_exact(path, {0.0, 0.2, 0.7083333, 1.0, 2.345, 3.5});
}

TEST_F(GltfPrecision, RiggedFigureIsWithinAMillionthOfTheSize) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedFigure/RiggedFigure.gltf");
  expect_exact(path, {0.0, 0.3, 0.625, 1.1, 1.25});
}

TEST_F(GltfPrecision, RiggedSimpleIsWithinAMillionthOfTheSize) {
  REQUIRE_SHARED_ASSET(path, "gltf/RiggedSimple/RiggedSimple.gltf");
  expect_exact(path, {0.0, 0.0417, 0.5, 1.77, 2.0833});
}

TEST_F(GltfPrecision, SimpleSkinIsWithinAMillionthOfTheSize) {
  REQUIRE_SHARED_ASSET(path, "gltf/SimpleSkin/SimpleSkin.gltf");
  expect_exact(path, {0.0, 0.5, 0.75, 1.3, 2.0, 3.21});
}

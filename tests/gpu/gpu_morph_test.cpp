// Morph targets in the skinning compute pass: morph, then skin, on lavapipe
// with the validation layer on, against the CPU's double-precision route
// (morph_mesh, then skin_reference).
#include <gtest/gtest.h>

#include <random>

#include "engine/gltf_morph_rigs.h"
#include "gpu/validated_gpu_test.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace kinema;
using kinema::gpu::Context;

namespace {

class GpuMorphTest : public kinema_test::ValidatedGpuTest {};

double diagonal(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

// Largest position and normal differences between the GPU and the CPU route.
std::pair<double, double> compare(gpu::GpuSkinner& skinner, SkinningMethod method, const Model& model,
                                  const MorphWeights& weights, const Transforms& T) {
  skinner.set_method(method);
  skinner.update_morph_weights(weights);
  skinner.skin(T);
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  Eigen::MatrixXd V, N, U, NU;
  morph_mesh(model.morphs, weights, model.V, model.N, V, N);
  skin_reference(method, model.skin, V, N, T, U, NU);
  double position = 0.0, normal = 0.0;
  for (Eigen::Index j = 0; j < U.rows(); ++j) {
    const Eigen::Vector3d p(positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]);
    const Eigen::Vector3d n(normals[3 * j], normals[3 * j + 1], normals[3 * j + 2]);
    position = std::max(position, (p - U.row(j).transpose()).norm());
    normal = std::max(normal, (n - NU.row(j).transpose()).norm());
  }
  return {position, normal};
}

// A grid of 40×50 vertices on one bone chain of 4 bones along x, with 20
// targets that each move a random tenth of the vertices.
Model synthetic_morphed_grid() {
  Model model;
  const int nx = 40, ny = 50;
  model.V.resize(nx * ny, 3);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) model.V.row(y * nx + x) << 4.0 * x / (nx - 1), 1.0 * y / (ny - 1), 0.0;
  model.F.resize(2 * (nx - 1) * (ny - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < ny; ++y)
    for (int x = 0; x + 1 < nx; ++x) {
      const int a = y * nx + x;
      model.F.row(f++) << a, a + 1, a + nx;
      model.F.row(f++) << a + 1, a + nx + 1, a + nx;
    }
  per_vertex_normals(model.V, model.F, model.N);
  for (int b = 0; b < 4; ++b) {
    Bone bone;
    bone.parent = b - 1;
    bone.length = 1.0;
    bone.rest_T = Eigen::Affine3d(Eigen::Translation3d(b, 0, 0));
    model.skeleton.push_back(bone);
  }
  std::vector<std::vector<int>> bones(model.V.rows());
  std::vector<std::vector<double>> weights(model.V.rows());
  for (Eigen::Index j = 0; j < model.V.rows(); ++j) {
    const double x = model.V(j, 0);
    const int b = std::min(3, static_cast<int>(x));
    const double s = x - b;
    bones[j] = {b, std::min(3, b + 1)};
    weights[j] = {1.0 - 0.5 * s, 0.5 * s};
  }
  build_compact_skin(model.skeleton, model.V, bones, weights, 4, model.skin);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> delta(-0.2, 0.2);
  MorphSet set;
  set.name = "grid";
  set.vertex_count = static_cast<int>(model.V.rows());
  for (int t = 0; t < 20; ++t) {
    MorphTarget target;
    target.name = "t" + std::to_string(t);
    for (int j = 0; j < model.V.rows(); ++j)
      if (random() % 10 == 0) target.vertices.push_back(j);
    target.position_deltas.resize(target.vertices.size(), 3);
    target.normal_deltas.resize(target.vertices.size(), 3);
    for (Eigen::Index k = 0; k < target.position_deltas.rows(); ++k)
      for (int c = 0; c < 3; ++c) target.position_deltas(k, c) = delta(random), target.normal_deltas(k, c) = delta(random);
    set.targets.push_back(target);
    set.default_weights.push_back(0.0);
  }
  model.morphs.push_back(set);
  return model;
}

}  // namespace

namespace {

// Every time of a morph rig's clip, both methods, against the CPU route.
void check_clip(const std::string& path, Context& context) {
  const Model model = load_gltf(path);
  gpu::GpuSkinner skinner(context);
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  skinner.upload_morphs(model.morphs);
  const double tolerance = 1e-5 * diagonal(model.V);
  for (const double t : {0.0, 0.5, 1.0, 1.7, 2.0}) {
    Skeleton posed;
    Transforms T;
    pose_at(model, 0, t, posed, T);
    for (const SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
      const auto [position, normal] = compare(skinner, method, model, morph_weights_at(model, 0, t), T);
      EXPECT_LE(position, tolerance) << path << " t " << t << " " << skinning_method_name(method);
      EXPECT_LE(normal, 1e-5) << path << " t " << t << " " << skinning_method_name(method);
    }
  }
}

}  // namespace

TEST_F(GpuMorphTest, MorphsThenSkinsTheGltfRigAsTheCpuDoesAtEveryTimeOfItsClip) {
  const std::string path = kinema_test::scratch_dir("gpu_morph_rig") + "/rig.gltf";
  gltf_test::morph_chain_rig().write_gltf(path);
  check_clip(path, *context);
}

TEST_F(GpuMorphTest, MorphsThenSkinsTheMorphSampleAsTheCpuDoes) {
  check_clip(kinema_test::source_path("assets/morph/blob.gltf"), *context);
}

TEST_F(GpuMorphTest, ManySparseTargetsAtRandomWeightsAndPosesMatchTheCpu) {
  const Model model = synthetic_morphed_grid();
  gpu::GpuSkinner skinner(*context);
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  skinner.upload_morphs(model.morphs);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> weight(-1.0, 1.5), angle(-60.0, 60.0);
  for (int trial = 0; trial < 5; ++trial) {
    Skeleton posed = model.skeleton;
    for (Bone& bone : posed) bone.xzx = Eigen::Vector3d(angle(random), angle(random), angle(random));
    Transforms T;
    forward_kinematics(posed, T);
    MorphWeights weights = {std::vector<double>(20)};
    for (double& w : weights[0]) w = trial == 0 ? 0.0 : weight(random);
    for (const SkinningMethod method : {SkinningMethod::Lbs, SkinningMethod::Dqs}) {
      const auto [position, normal] = compare(skinner, method, model, weights, T);
      EXPECT_LE(position, 1e-5 * diagonal(model.V)) << "trial " << trial;
      EXPECT_LE(normal, 1e-4) << "trial " << trial;
    }
  }
}

TEST_F(GpuMorphTest, AMeshWithoutMorphsIgnoresThemAndANewUploadClearsThem) {
  const Model model = synthetic_morphed_grid();
  gpu::GpuSkinner skinner(*context);
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  skinner.upload_morphs(model.morphs);
  skinner.update_morph_weights({std::vector<double>(20, 1.0)});
  // upload() again: no morphs, so the rest mesh comes out unmoved at rest.
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  skinner.skin(Transforms(model.skeleton.size(), Eigen::Affine3d::Identity()));
  std::vector<float> positions, normals;
  skinner.read_back(positions, normals);
  for (Eigen::Index j = 0; j < model.V.rows(); ++j)
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(positions[3 * j + c], model.V(j, c), 1e-6);
}

TEST_F(GpuMorphTest, RejectsWeightsThatDoNotFitAndTargetsOutsideTheMesh) {
  Model model = synthetic_morphed_grid();
  gpu::GpuSkinner skinner(*context);
  skinner.upload(model.skin, model.V, model.N, model.skeleton.size());
  skinner.upload_morphs(model.morphs);
  EXPECT_THROW(skinner.update_morph_weights({std::vector<double>(19, 0.0)}), Error);
  EXPECT_THROW(skinner.update_morph_weights({}), Error);
  EXPECT_THROW(skinner.update_morph_weights({std::vector<double>(20, std::nan(""))}), Error);
  model.morphs[0].targets[3].vertices.back() = static_cast<int>(model.V.rows());
  EXPECT_THROW(skinner.upload_morphs(model.morphs), Error);
}

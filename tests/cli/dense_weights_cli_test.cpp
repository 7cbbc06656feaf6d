// The dense-weights rig (tests/dense_weights_rig.h: small negatives, up to 18
// non-zero weights per vertex, rows summing to 1) through the real binary:
// info, pose, pose --gpu, ik and export.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "dense_weights_rig.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/pose_at.h"
#include "test_assets.h"

using kinema_test::run_kinema;

namespace {

Eigen::MatrixXd obj_vertices(const std::string& path) {
  std::vector<Eigen::Vector3d> rows;
  std::stringstream in(kinema_test::file_text(path));
  std::string line;
  while (std::getline(in, line)) {
    Eigen::Vector3d v;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &v[0], &v[1], &v[2]) == 3) rows.push_back(v);
  }
  Eigen::MatrixXd U(rows.size(), 3);
  for (std::size_t j = 0; j < rows.size(); ++j) U.row(j) = rows[j].transpose();
  return U;
}

// SPEC §1 with weights W, by hand.
Eigen::MatrixXd lbs(const kinema_test::DenseRig& rig, const Eigen::MatrixXd& W, const kinema::Transforms& T) {
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(rig.V.rows(), 3);
  for (Eigen::Index j = 0; j < rig.V.rows(); ++j)
    for (int i = 0; i < kinema_test::DenseRig::kBones; ++i)
      U.row(j) += W(j, i) * (T[i] * Eigen::Vector3d(rig.V.row(j).transpose())).transpose();
  return U;
}

class DenseWeightsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = kinema_test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path = rig.write(dir);
  }
  // The pose of the rig's clip at t = 1, by the engine's FK.
  kinema::Transforms clip_end() const {
    kinema::Skeleton posed;
    kinema::Transforms T;
    kinema::pose_at(kinema::load_model(path), 0, 1.0, posed, T);
    return T;
  }
  kinema_test::DenseRig rig;
  std::string dir, path;
};

}  // namespace

TEST_F(DenseWeightsCli, InfoReportsTheNegativesTheInfluencesKeptAndTheDropBound) {
  const auto result = run_kinema("info " + kinema_test::quoted(path) + " --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json info = nlohmann::json::parse(result.output);
  std::size_t negatives = 0;
  for (Eigen::Index j = 0; j < rig.W.size(); ++j) negatives += rig.W.data()[j] < 0.0;
  EXPECT_EQ(info["negative_weights"].get<std::size_t>(), negatives);
  EXPECT_DOUBLE_EQ(info["smallest_weight"].get<double>(), rig.W.minCoeff());
  EXPECT_EQ(info["influences_in_file"], 18);
  EXPECT_EQ(info["influences_kept"], 18);
  EXPECT_LE(info["dropped_bound_of_size"].get<double>(), 1e-7);
  const auto text = run_kinema("info " + kinema_test::quoted(path));
  EXPECT_NE(text.output.find("negative weights: " + std::to_string(negatives) + " (smallest -7.5e-05)"),
            std::string::npos)
      << text.output;
  EXPECT_NE(text.output.find("at most 18 kept of the file's 18"), std::string::npos) << text.output;
}

TEST_F(DenseWeightsCli, PoseIsTheExactLbsAndTheGpuPoseWithinAMillionthOfTheSize) {
  const Eigen::MatrixXd exact = lbs(rig, rig.W, clip_end());
  ASSERT_EQ(run_kinema("pose " + kinema_test::quoted(path) + " --time 1 --out " + kinema_test::quoted(dir + "/cpu.obj")).status, 0);
  const Eigen::MatrixXd cpu = obj_vertices(dir + "/cpu.obj");
  ASSERT_EQ(cpu.rows(), exact.rows());
  EXPECT_LE((cpu - exact).rowwise().norm().maxCoeff(), 1e-12 * rig.size());
  setenv("KINEMA_VALIDATION", "1", 1);
  const auto gpu = run_kinema("pose " + kinema_test::quoted(path) + " --time 1 --gpu --out " + kinema_test::quoted(dir + "/gpu.obj"));
  ASSERT_EQ(gpu.status, 0) << gpu.output;
  EXPECT_EQ(gpu.output.find("kinema: vulkan "), std::string::npos) << "validation: " << gpu.output;
  const Eigen::MatrixXd on_gpu = obj_vertices(dir + "/gpu.obj");
  ASSERT_EQ(on_gpu.rows(), exact.rows());
  EXPECT_LE((on_gpu - exact).rowwise().norm().maxCoeff(), 1e-6 * rig.size());
}

TEST_F(DenseWeightsCli, IkReachesATargetOnTheDenseRig) {
  const std::string out = dir + "/ik.json";
  const auto result = run_kinema("ik " + kinema_test::quoted(path) + " --target 17=12,6,0 --out " + kinema_test::quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json r = nlohmann::json::parse(kinema_test::file_text(out));
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_LT(r["objective"].get<double>(), 1e-6);
}

TEST_F(DenseWeightsCli, ExportClampsTheNegativesAndPrintsHowFarThatMovesTheMesh) {
  const std::string out = dir + "/dense.gltf";
  const auto result = run_kinema("export " + kinema_test::quoted(path) + " --out " + kinema_test::quoted(out));
  ASSERT_EQ(result.status, 0) << result.output;
  // The compact skin's negatives: the file's, less those it may leave out
  // (moving a vertex by under 1e-7 of the size).
  const kinema::Model model = kinema::load_model(path);
  std::size_t negatives = 0;
  for (const float w : model.skin.weights) negatives += w < 0.0f;
  ASSERT_GT(negatives, 0u);
  const std::string head = "clamped " + std::to_string(negatives) + " negative weights";
  const std::size_t at = result.output.find(head);
  ASSERT_NE(at, std::string::npos) << result.output;
  const std::size_t moves = result.output.find("moves the mesh by ", at);
  ASSERT_NE(moves, std::string::npos) << result.output;
  const double printed = std::strtod(result.output.c_str() + moves + 18, nullptr);

  // Measured independently: the clamped, renormalised weights against the
  // file's, under each bone bent 90° alone.
  Eigen::MatrixXd clamped = rig.W.cwiseMax(0.0);
  for (Eigen::Index j = 0; j < clamped.rows(); ++j) clamped.row(j) /= clamped.row(j).sum();
  double measured = 0.0;
  for (std::size_t b = 0; b < model.skeleton.size(); ++b) {
    kinema::Skeleton posed = model.skeleton;
    posed[b].xzx = Eigen::Vector3d(0, 90, 0);
    kinema::Transforms T;
    kinema::forward_kinematics(posed, T);
    measured = std::max(measured, (lbs(rig, clamped, T) - lbs(rig, rig.W, T)).rowwise().norm().maxCoeff());
  }
  EXPECT_GT(measured, 0.0);
  // (The exporter starts from the compact skin, which may leave out weights
  // moving a vertex by under 1e-7 of the size.)
  EXPECT_NEAR(printed, measured, 1e-2 * measured);

  // glTF wants weights ≥ 0, as many sets of four as the busiest vertex needs.
  const nlohmann::json document = nlohmann::json::parse(kinema_test::file_text(out));
  const auto& attributes = document["meshes"][0]["primitives"][0]["attributes"];
  int most = 0;
  for (Eigen::Index j = 0; j < rig.W.rows(); ++j) most = std::max(most, static_cast<int>((rig.W.row(j).array() > 0.0).count()));
  const int sets = (most + 3) / 4;
  EXPECT_TRUE(attributes.contains("JOINTS_" + std::to_string(sets - 1))) << most << " positive weights";
  EXPECT_FALSE(attributes.contains("JOINTS_" + std::to_string(sets)));
  const kinema::Model exported = kinema::load_gltf(out);
  EXPECT_EQ(exported.skin.negative_weights, 0u);
  EXPECT_EQ(exported.skin.kept_influences, most);
}

// A course rig with dense weights and small negatives (tests/dense_weights_rig.h):
// it loads, the compact skin keeps what the rig needs, and every fast path
// stays within 1e-6 of the size of SPEC §1's LBS with the file's weights.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "dense_weights_rig.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/skin_job.h"
#include "test_assets.h"

using namespace kinema;

namespace {

// SPEC §1 by hand, from the generator's weights (not the loaded ones).
Eigen::MatrixXd exact_lbs(const kinema_test::DenseRig& rig, const Transforms& T) {
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(rig.V.rows(), 3);
  for (Eigen::Index j = 0; j < rig.V.rows(); ++j)
    for (int i = 0; i < kinema_test::DenseRig::kBones; ++i)
      U.row(j) += rig.W(j, i) * (T[i] * Eigen::Vector3d(rig.V.row(j).transpose())).transpose();
  return U;
}

Transforms random_pose(const Skeleton& skeleton, std::mt19937& random) {
  std::uniform_real_distribution<double> angle(-60.0, 60.0);
  Skeleton posed = skeleton;
  for (Bone& bone : posed) bone.xzx = Eigen::Vector3d(angle(random), angle(random), angle(random));
  Transforms T;
  forward_kinematics(posed, T);
  return T;
}

class DenseWeights : public ::testing::Test {
 protected:
  // A folder per test: CTest runs this fixture's tests in parallel.
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    model = load_course_rig(rig.write(kinema_test::scratch_dir("dense_weights_" + name)));
  }
  kinema_test::DenseRig rig;
  Model model;
};

}  // namespace

TEST_F(DenseWeights, LoadWithTheirNegativesCountedAndEveryRowsWeightsKept) {
  std::size_t negatives = 0;
  for (Eigen::Index j = 0; j < rig.W.rows(); ++j)
    for (Eigen::Index i = 0; i < rig.W.cols(); ++i) negatives += rig.W(j, i) < 0.0;
  EXPECT_EQ(model.skin.negative_weights, negatives);
  EXPECT_DOUBLE_EQ(model.skin.smallest_weight, rig.W.minCoeff());
  EXPECT_LT(model.skin.smallest_weight, -7e-5);
  EXPECT_EQ(model.skin.source_influences, 18);
  EXPECT_EQ(model.skin.kept_influences, 18);
  EXPECT_EQ(model.skin.influences, 24);
  EXPECT_LE(model.skin.dropped_bound, 1e-7 * rig.size());
  EXPECT_EQ(model.renormalised_vertices, 0);
  EXPECT_EQ(model.W, rig.W);  // the file's weights, as they are
}

TEST_F(DenseWeights, EveryFastPathStaysWithinAMillionthOfTheSizeOfTheExactPose) {
  std::mt19937 random(18u);
  std::vector<float> rest, rest_normals;
  for (Eigen::Index j = 0; j < model.V.rows(); ++j)
    for (int c = 0; c < 3; ++c) rest.push_back(static_cast<float>(model.V(j, c))), rest_normals.push_back(static_cast<float>(model.N(j, c)));
  double worst_reference = 0.0, worst_fast = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Transforms T = random_pose(model.skeleton, random);
    const Eigen::MatrixXd exact = exact_lbs(rig, T);
    Eigen::MatrixXd reference, normals;
    skin_reference(SkinningMethod::Lbs, model.skin, model.V, model.N, T, reference, normals);
    EXPECT_LE((reference - exact).rowwise().norm().maxCoeff(), 1e-6 * rig.size()) << "reference, trial " << trial;
    worst_reference = std::max(worst_reference, (reference - exact).rowwise().norm().maxCoeff());
    std::vector<float> palette;
    bone_palette(T, palette);
    for (SkinSimd simd : {SkinSimd::Scalar, SkinSimd::Avx2, SkinSimd::Avx512}) {
      if (!skin_simd_supported(simd)) continue;
      std::vector<float> positions(rest.size()), out_normals(rest.size());
      SkinJob job;
      job.skin = &model.skin;
      job.rest_positions = rest.data();
      job.rest_normals = rest_normals.data();
      job.palette = palette.data();
      job.palette_bones = palette.size() / 12;
      job.simd = simd;
      job.positions = positions.data();
      job.normals = out_normals.data();
      job.Run();
      double worst = 0.0;
      for (Eigen::Index j = 0; j < exact.rows(); ++j)
        worst = std::max(worst, (Eigen::Vector3d(positions[3 * j], positions[3 * j + 1], positions[3 * j + 2]) -
                                 exact.row(j).transpose()).norm());
      EXPECT_LE(worst, 1e-6 * rig.size()) << skin_simd_name(simd) << ", trial " << trial;
      worst_fast = std::max(worst_fast, worst);
    }
  }
  std::cout << "largest error as a fraction of the size: skin_reference " << worst_reference / rig.size()
            << ", SkinJob " << worst_fast / rig.size() << "\n";
}

TEST_F(DenseWeights, TruncatingToEightInfluencesWouldNotBeWithinTheBound) {
  // Why the compact skin keeps 18 here: capped at 8 (the old layout) the bound
  // and the measured error both exceed a millionth of the size.
  CompactSkin eight;
  build_compact_skin(model.skeleton, model.V, model.W, 8, eight);
  EXPECT_GT(eight.dropped_bound, 1e-6 * rig.size());
  std::mt19937 random(8u);
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Transforms T = random_pose(model.skeleton, random);
    Eigen::MatrixXd U, NU;
    skin_reference(SkinningMethod::Lbs, eight, model.V, Eigen::MatrixXd(0, 3), T, U, NU);
    worst = std::max(worst, (U - exact_lbs(rig, T)).rowwise().norm().maxCoeff());
  }
  EXPECT_GT(worst, 1e-6 * rig.size());
  EXPECT_LE(worst, eight.dropped_bound);
  std::cout << "eight influences: error " << worst / rig.size() << ", bound " << eight.dropped_bound / rig.size()
            << " of the size\n";
}

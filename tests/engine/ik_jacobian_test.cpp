// The two Jacobians of the IK objective: the seed's finite differences and the
// analytic one, against hand-derived values and against central differences.
#include <gtest/gtest.h>

#include <random>

#include "ik_test_rigs.h"
#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/kinematics_jacobian.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::Skeleton;

// Two unit bones along +x from the origin; bone 0 bent 90° about z, so the
// chain runs up +y and the tip of bone 1 is at (0, 2, 0).
Skeleton bent_two_bone_chain() {
  Skeleton skeleton(2);
  skeleton[0].length = 1.0;
  skeleton[0].xzx = Eigen::Vector3d(0, 90, 0);
  skeleton[1].parent = 0;
  skeleton[1].length = 1.0;
  skeleton[1].rest_T.translation() = Eigen::Vector3d(1, 0, 0);
  return skeleton;
}

// By hand, per radian: bone 0's θ3 turns about x through the origin: x × (0,2,0)
// = (0,0,2); its θ2 about z: z × (0,2,0) = (−2,0,0); its θ1 about the bent bone's
// own axis y, which passes through the tip: 0. Bone 1 pivots at (0,1,0): θ2 about
// z gives z × (0,1,0) = (−1,0,0); θ1 and θ3 about y, along the arm: 0.
Eigen::MatrixXd hand_jacobian() {
  const double c = M_PI / 180.0;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 6);
  J.col(1) = Eigen::Vector3d(-2, 0, 0) * c;
  J.col(2) = Eigen::Vector3d(0, 0, 2) * c;
  J.col(4) = Eigen::Vector3d(-1, 0, 0) * c;
  return J;
}

// Central differences, O(h²), an independent route to the Jacobian.
Eigen::MatrixXd central_differences(const Skeleton& skeleton, const Eigen::VectorXi& b) {
  const double h = 1e-4;
  const Eigen::VectorXd A = kinema::skeleton_angles(skeleton);
  Eigen::MatrixXd J(3 * b.size(), A.size());
  for (Eigen::Index j = 0; j < A.size(); ++j) {
    Eigen::VectorXd plus = A, minus = A;
    plus(j) += h;
    minus(j) -= h;
    J.col(j) = (kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, plus), b) -
                kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, minus), b)) /
               (2 * h);
  }
  return J;
}

TEST(AnalyticKinematicsJacobian, MatchesHandDerivedTwoBoneChain) {
  Eigen::MatrixXd J;
  kinema::analytic_kinematics_jacobian(bent_two_bone_chain(), Eigen::VectorXi::Constant(1, 1), J);
  ASSERT_EQ(J.rows(), 3);
  ASSERT_EQ(J.cols(), 6);
  EXPECT_LT((J - hand_jacobian()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(KinematicsJacobian, FiniteDifferencesMatchHandDerivedTwoBoneChain) {
  Eigen::MatrixXd J;
  kinema::kinematics_jacobian(bent_two_bone_chain(), Eigen::VectorXi::Constant(1, 1), J);
  ASSERT_EQ(J.rows(), 3);
  ASSERT_EQ(J.cols(), 6);
  // Forward differences with h = 1e-7°: truncation ~ h·|x''| and rounding ~ ε/h.
  EXPECT_LT((J - hand_jacobian()).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(AnalyticKinematicsJacobian, IsZeroForBonesThatAreNotAncestors) {
  // Bone 1 is not an ancestor of bone 0: moving it cannot move bone 0's tip.
  Eigen::MatrixXd J;
  kinema::analytic_kinematics_jacobian(bent_two_bone_chain(), Eigen::VectorXi::Constant(1, 0), J);
  EXPECT_EQ(J.rightCols(3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(J.leftCols(3).cwiseAbs().maxCoeff(), 0.0);
}

void expect_agrees_with_central_differences(const Skeleton& skeleton, const Eigen::VectorXi& b) {
  Eigen::MatrixXd analytic;
  kinema::analytic_kinematics_jacobian(skeleton, b, analytic);
  const Eigen::MatrixXd reference = central_differences(skeleton, b);
  // Entries scale with the model size L (per degree: L·π/180); central
  // differences are accurate to ~1e-9 of that here.
  const double scale = kinema_test::total_length(skeleton) * M_PI / 180.0;
  ASSERT_EQ(analytic.rows(), reference.rows());
  ASSERT_EQ(analytic.cols(), reference.cols());
  EXPECT_LT((analytic - reference).cwiseAbs().maxCoeff(), 1e-8 * scale);
}

TEST(AnalyticKinematicsJacobian, AgreesWithCentralDifferencesOnRandomChains) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Skeleton skeleton = kinema_test::random_chain(12, rng, false);
    skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
    Eigen::VectorXi b(2);
    b << 11, 5;
    expect_agrees_with_central_differences(skeleton, b);
  }
}

TEST(AnalyticKinematicsJacobian, AgreesWithCentralDifferencesOnRandomTrees) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    Skeleton skeleton = kinema_test::random_tree(20, 4, rng, false);
    skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
    expect_agrees_with_central_differences(skeleton, kinema_test::leaves(skeleton));
  }
}

TEST(AnalyticKinematicsJacobian, AgreesWithCentralDifferencesWhenBonesAreListedChildrenFirst) {
  // Bone 0 is the leaf, bone 2 the root: the evaluation order must not follow the list.
  std::mt19937 rng(13);
  Skeleton skeleton = kinema_test::random_skeleton({-1, 0, 1}, rng, false);
  std::swap(skeleton[0], skeleton[2]);
  skeleton[0].parent = 1;
  skeleton[1].parent = 2;
  skeleton[2].parent = -1;
  skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
  expect_agrees_with_central_differences(skeleton, Eigen::VectorXi::Constant(1, 0));
}

TEST(KinematicsJacobian, AgreesWithAnalyticOnRandomTrees) {
  std::mt19937 rng(14);
  Skeleton skeleton = kinema_test::random_tree(16, 3, rng, false);
  skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  Eigen::MatrixXd finite, analytic;
  kinema::kinematics_jacobian(skeleton, b, finite);
  kinema::analytic_kinematics_jacobian(skeleton, b, analytic);
  const double scale = kinema_test::total_length(skeleton) * M_PI / 180.0;
  EXPECT_LT((finite - analytic).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

TEST(TipsAndJacobian, TipsMatchForwardKinematicsAtOtherAngles) {
  std::mt19937 rng(15);
  const Skeleton skeleton = kinema_test::random_tree(15, 3, rng, true);
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  kinema::KinematicsWorkspace work(skeleton);
  Eigen::VectorXd x;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd A = kinema_test::random_admissible_angles(skeleton, rng);
    kinema::tips_and_jacobian(skeleton, A, b, work, x, nullptr);
    const Eigen::VectorXd expected =
        kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, A), b);
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-12 * kinema_test::total_length(skeleton));
  }
}

}  // namespace

TEST(AnalyticKinematicsJacobian, AgreesWithCentralDifferencesUnderAClipsMotion) {
  // A glTF clip's motion moves, turns and uniformly scales each bone before its angles.
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> offset(-0.3, 0.3), scale(0.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Skeleton skeleton = kinema_test::random_chain(8, rng, false);
    skeleton = kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
    for (kinema::Bone& bone : skeleton)
      bone.motion = Eigen::Translation3d(offset(rng), offset(rng), offset(rng)) *
                    Eigen::Affine3d(kinema_test::random_rotation(rng, 60.0)) * Eigen::Scaling(scale(rng));
    Eigen::VectorXi b(2);
    b << 7, 3;
    expect_agrees_with_central_differences(skeleton, b);
  }
}

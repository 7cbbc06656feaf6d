// Orientation goals and weights: the residual and its Jacobian against an
// independent route (forward kinematics, central differences), hand-derived
// results, and LM reaching random reachable 6-DoF goals on chains and trees.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <random>

#include "ik_full_body.h"
#include "ik_test_rigs.h"
#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/ik_residual.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::IkJob;
using kinema::Skeleton;

// Rotation of bone b's frame T_b · rest_T_b, from forward_kinematics.
Eigen::Matrix3d frame_rotation(const Skeleton& skeleton, int b) {
  kinema::Transforms T;
  kinema::forward_kinematics(skeleton, T);
  return (T[b] * skeleton[b].rest_T).linear();
}

Eigen::Vector4d wxyz(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

// Goals with every effector oriented, at random weights when asked.
kinema::IkGoals random_goals(const Skeleton& skeleton, const Eigen::VectorXi& b, std::mt19937& rng,
                             bool weighted) {
  std::uniform_real_distribution<double> weight(0.2, 3.0);
  kinema::IkGoals goals;
  goals.effectors = b;
  goals.size = kinema_test::total_length(skeleton);
  const Skeleton goal_pose =
      kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
  goals.positions = kinema::transformed_tips(goal_pose, b);
  goals.position_weights = Eigen::VectorXd::Ones(b.size());
  goals.rotation_weights = Eigen::VectorXd::Ones(b.size());
  for (Eigen::Index e = 0; e < b.size(); ++e) {
    goals.oriented.push_back(static_cast<int>(e));
    goals.rotations.push_back(frame_rotation(goal_pose, b(e)));
    if (weighted) {
      goals.position_weights(e) = weight(rng);
      goals.rotation_weights(e) = weight(rng);
    }
  }
  return goals;
}

void expect_residual_agrees(const Skeleton& skeleton, const kinema::IkGoals& goals,
                            const Eigen::VectorXd& A) {
  kinema::IkResidual residual(skeleton, goals, false);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  residual.evaluate(A, r, &J);
  const Eigen::Index k = goals.effectors.size();
  ASSERT_EQ(r.size(), 6 * k);
  // Values: by forward kinematics and Eigen's angle-axis, not the solver's pass.
  const Skeleton posed = kinema::copy_skeleton_at(skeleton, A);
  const Eigen::VectorXd tips = kinema::transformed_tips(posed, goals.effectors);
  for (Eigen::Index e = 0; e < k; ++e) {
    const Eigen::Vector3d position =
        std::sqrt(goals.position_weights(e)) * (tips.segment<3>(3 * e) - goals.positions.segment<3>(3 * e));
    EXPECT_LT((r.segment<3>(3 * e) - position).norm(), 1e-12 * goals.size);
    const Eigen::AngleAxisd turn(frame_rotation(posed, goals.effectors(e)) * goals.rotations[e].transpose());
    const Eigen::Vector3d orientation =
        std::sqrt(goals.rotation_weights(e)) * goals.size * turn.angle() * turn.axis();
    EXPECT_LT((r.segment<3>(3 * k + 3 * e) - orientation).norm(), 1e-10 * goals.size);
  }
  // Columns: central differences of the residual, O(h²).
  const double h = 1e-4;
  const double scale = 3.0 * goals.size * M_PI / 180.0;
  for (Eigen::Index j = 0; j < A.size(); ++j) {
    Eigen::VectorXd plus = A, minus = A, r_plus, r_minus;
    plus(j) += h;
    minus(j) -= h;
    residual.evaluate(plus, r_plus, nullptr);
    residual.evaluate(minus, r_minus, nullptr);
    const Eigen::VectorXd column = (r_plus - r_minus) / (2 * h);
    EXPECT_LT((J.col(j) - column).cwiseAbs().maxCoeff(), 1e-8 * scale) << "column " << j;
  }
}

TEST(IkResidual, OrientationRowsAgreeWithCentralDifferencesOnRandomChains) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 20; ++trial) {
    const Skeleton skeleton = kinema_test::random_chain(8, rng, false);
    // The leaf (7) and bones 5 and 3 up the chain.
    Eigen::VectorXi b = Eigen::VectorXi::LinSpaced(3, 7, 3);
    expect_residual_agrees(skeleton, random_goals(skeleton, b, rng, trial % 2 == 1),
                           kinema_test::random_admissible_angles(skeleton, rng));
  }
}

TEST(IkResidual, OrientationRowsAgreeWithCentralDifferencesOnRandomTrees) {
  std::mt19937 rng(52);
  for (int trial = 0; trial < 10; ++trial) {
    const Skeleton skeleton = kinema_test::random_tree(16, 3, rng, false);
    expect_residual_agrees(skeleton, random_goals(skeleton, kinema_test::leaves(skeleton), rng, true),
                           kinema_test::random_admissible_angles(skeleton, rng));
  }
}

TEST(IkResidual, OrientationRowsAgreeWithCentralDifferencesNearAHalfTurn) {
  // One bone whose frame is 179° from its goal: J_l⁻¹ far from the identity.
  Skeleton skeleton(1);
  skeleton[0].length = 1.0;
  kinema::IkGoals goals;
  goals.effectors = Eigen::VectorXi::Zero(1);
  goals.positions = Eigen::Vector3d(1, 0, 0);
  goals.position_weights = Eigen::VectorXd::Ones(1);
  goals.oriented = {0};
  goals.rotations = {Eigen::AngleAxisd(179.0 * M_PI / 180.0, Eigen::Vector3d(0, 0.6, 0.8)).toRotationMatrix()};
  goals.rotation_weights = Eigen::VectorXd::Ones(1);
  goals.size = 1.0;
  expect_residual_agrees(skeleton, goals, Eigen::Vector3d(5, -3, 2));
}

TEST(IkResidual, PositionRowsWithUnitWeightsAreTipsMinusGoalsBitForBit) {
  // The seed's problem: the residual and Jacobian are exactly what the
  // position-only solver has always used.
  std::mt19937 rng(53);
  const Skeleton skeleton = kinema_test::random_tree(20, 4, rng, true);
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  kinema::IkGoals goals;
  goals.effectors = b;
  goals.positions = kinema::transformed_tips(
      kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng)), b);
  goals.position_weights = Eigen::VectorXd::Ones(b.size());
  goals.size = kinema_test::total_length(skeleton);
  const Eigen::VectorXd A = kinema_test::random_admissible_angles(skeleton, rng);
  kinema::IkResidual residual(skeleton, goals, false);
  Eigen::VectorXd r, x;
  Eigen::MatrixXd J, J_tips;
  residual.evaluate(A, r, &J);
  kinema::KinematicsWorkspace work(skeleton);
  kinema::tips_and_jacobian(skeleton, A, b, work, x, &J_tips);
  EXPECT_EQ(r, Eigen::VectorXd(x - goals.positions));
  EXPECT_EQ(J, J_tips);
}

TEST(IkJob, ReportsTheAngleOfAFrameToItsGoal) {
  // At rest bone 1's frame is the identity; a goal turned 30° about y is 30° away.
  const Skeleton skeleton = kinema_test::two_unit_bones();
  IkJob job;
  job.skeleton = &skeleton;
  job.effectors = Eigen::VectorXi::Constant(1, 1);
  job.targets = Eigen::Vector3d(2, 0, 0);
  job.oriented = Eigen::VectorXi::Zero(1);
  job.orientations = wxyz(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()).toRotationMatrix());
  job.max_iterations = 1;
  job.weights = Eigen::Vector2d(1, 0);  // no pull on the frame: the rest pose is the answer
  job.Run();
  EXPECT_NEAR(job.orientation_errors_deg(0), 30.0, 1e-9);
  EXPECT_NEAR(job.position_errors(0), 0.0, 1e-15);
}

TEST(IkJob, TurnsAFrameToAnOrientationOnlyGoal) {
  // Position weight 0: only the frame counts. Bone 1 pointing along +y needs
  // a 90° turn about z somewhere in the chain; the tip can be anywhere.
  const Skeleton skeleton = kinema_test::two_unit_bones();
  const Eigen::Matrix3d goal = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  IkJob job;
  job.skeleton = &skeleton;
  job.effectors = Eigen::VectorXi::Constant(1, 1);
  job.targets = Eigen::Vector3d(50, 50, 50);
  job.oriented = Eigen::VectorXi::Zero(1);
  job.orientations = wxyz(goal);
  job.weights = Eigen::Vector2d(0, 1);
  job.Run();
  EXPECT_TRUE(job.converged);
  const Skeleton solved = kinema::copy_skeleton_at(skeleton, job.angles);
  EXPECT_LT((frame_rotation(solved, 1) - goal).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(job.orientation_errors_deg(0), 1e-4);
}

TEST(IkJob, WeightsSettleTwoPullingGoalsAtTheirWeightedMean) {
  // Two goals on the same tip: w_a‖x − a‖² + w_b‖x − b‖² is least at
  // (w_a·a + w_b·b) / (w_a + w_b), here (3·a + b)/4, which the chain reaches.
  const Skeleton skeleton = kinema_test::two_unit_bones();
  const Eigen::Vector3d a(0.4, 1.2, 0.2), b(1.6, -0.4, 0.6);
  IkJob job;
  job.skeleton = &skeleton;
  job.effectors = Eigen::VectorXi::Constant(2, 1);
  job.targets.resize(6);
  job.targets << a, b;
  job.weights = Eigen::Vector4d(3, 0, 1, 0);
  job.max_iterations = 200;
  job.Run();
  const Eigen::Vector3d tip =
      kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, job.angles), Eigen::VectorXi::Constant(1, 1));
  EXPECT_LT((tip - (3 * a + b) / 4).norm(), 1e-6);
  EXPECT_NEAR(job.position_errors(0), (tip - a).norm(), 1e-12);
  EXPECT_NEAR(job.position_errors(1), (tip - b).norm(), 1e-12);
  EXPECT_TRUE(std::isnan(job.orientation_errors_deg(0)));
}

// Share of random reachable 6-DoF goals (positions and frames of random
// admissible poses at the leaves) that LM reaches from the rest pose:
// positions within 1e-5·L and frames within 0.01°.
double six_dof_reach_rate(const std::function<Skeleton(std::mt19937&)>& make, int trials, unsigned seed,
                          int max_iterations) {
  std::mt19937 rng(seed);
  int reached = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Skeleton skeleton = make(rng);
    const Eigen::VectorXi b = kinema_test::leaves(skeleton);
    const Skeleton goal_pose =
        kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng));
    IkJob job;
    job.skeleton = &skeleton;
    job.effectors = b;
    job.targets = kinema::transformed_tips(goal_pose, b);
    job.oriented.resize(b.size());
    job.orientations.resize(4 * b.size());
    for (Eigen::Index e = 0; e < b.size(); ++e) {
      job.oriented(e) = static_cast<int>(e);
      job.orientations.segment<4>(4 * e) = wxyz(frame_rotation(goal_pose, b(e)));
    }
    job.max_iterations = max_iterations;
    job.Run();
    const double size = kinema_test::total_length(skeleton);
    if (job.converged && job.position_errors.maxCoeff() <= 1e-5 * size &&
        job.orientation_errors_deg.maxCoeff() <= 0.01)
      ++reached;
  }
  return static_cast<double>(reached) / trials;
}

TEST(IkJob, LevenbergMarquardtReachesReachable6DofGoalsOnLimitedChains) {
  const double rate = six_dof_reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_chain(8, rng, true); }, 300, 61, 100);
  EXPECT_GE(rate, 0.99);
}

TEST(IkJob, LevenbergMarquardtReachesReachable6DofGoalsOnFreeChains) {
  const double rate = six_dof_reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_chain(8, rng, false); }, 300, 62, 100);
  EXPECT_GE(rate, 0.99);
}

TEST(IkJob, LevenbergMarquardtReachesReachable6DofGoalsOnLimitedTrees) {
  const double rate = six_dof_reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_tree(24, 3, rng, true); }, 200, 63, 200);
  EXPECT_GE(rate, 0.99);
}

// Goals of ik_full_body.h reached in 1000 iterations, out of `count`.
int full_body_reached(const int count, const unsigned seed, const bool feet) {
  const kinema_test::FullBodyGoals goals = kinema_test::full_body_goals(count, seed, feet);
  int reached = 0;
  for (size_t g = 0; g < goals.frames.size(); ++g) {
    kinema::IkJob job = kinema_test::full_body_job(goals, g);
    job.max_iterations = 1000;
    job.Run();
    reached += kinema_test::full_body_solved(goals, g, job.angles);
  }
  return reached;
}

// Head, hands and feet of an 18-bone humanoid at once, each a position and a
// rotation, from rest. Before steps that leave the limits were pinned, limbs
// restarted alone and the root turned first (levenberg_marquardt.h), 63.7% of
// the benchmark's 1000 such goals were reached (bench/ik_kdl_bench.cpp).
TEST(IkJob, LevenbergMarquardtReachesFullBody6DofGoalsOnAHumanoid) {
  EXPECT_GE(full_body_reached(100, 64, true), 98);
}

// The same with the ankles as effectors, which over-determine the legs: 50
// of these 100 goals before.
TEST(IkJob, LevenbergMarquardtReachesFullBody6DofGoalsWithTheAnklesAsEffectors) {
  EXPECT_GE(full_body_reached(100, 64, false), 95);
}

}  // namespace

// Results of the IK solvers: descent at every step, limits, unreachable goals,
// several effectors, and reaching goals known to be reachable.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "ik_test_rigs.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/end_effectors_objective_and_gradient.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/line_search.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::IkJob;
using kinema::Skeleton;

// n unit bones in a straight line along +x from the origin.
Skeleton straight_chain(int n) {
  Skeleton skeleton(n);
  for (int i = 0; i < n; ++i) {
    skeleton[i].parent = i - 1;
    skeleton[i].length = 1.0;
    skeleton[i].rest_T.translation() = Eigen::Vector3d(i, 0, 0);
  }
  return skeleton;
}

IkJob job_for(const Skeleton& skeleton, const Eigen::VectorXi& effectors,
              const Eigen::VectorXd& targets, const std::string& solver, int max_iterations) {
  IkJob job;
  job.skeleton = &skeleton;
  job.effectors = effectors;
  job.targets = targets;
  job.solver = solver;
  job.max_iterations = max_iterations;
  return job;
}

// Goals that some admissible pose reaches exactly: the tips at random angles.
Eigen::VectorXd reachable_targets(const Skeleton& skeleton, const Eigen::VectorXi& b,
                                  std::mt19937& rng) {
  return kinema::transformed_tips(
      kinema::copy_skeleton_at(skeleton, kinema_test::random_admissible_angles(skeleton, rng)), b);
}

TEST(LineSearch, HalvesFromMaxStepUntilTheObjectiveDrops) {
  // f(z) = z² at z = 1 with dz = f'(1) = 2: z − 2α lowers f once α < 1, and the
  // first of 10000 / 2^k below 1 is 10000 / 2^14.
  const std::function<double(const Eigen::VectorXd&)> f = [](const Eigen::VectorXd& z) {
    return z.squaredNorm();
  };
  const std::function<void(Eigen::VectorXd&)> identity = [](Eigen::VectorXd&) {};
  const double alpha = kinema::line_search(f, identity, Eigen::VectorXd::Ones(1),
                                           Eigen::VectorXd::Constant(1, 2.0), 10000.0);
  EXPECT_EQ(alpha, 10000.0 / 16384.0);
}

TEST(LineSearch, ReturnsZeroWhenNoStepAboveTheThresholdDescends) {
  // At the minimum of z² every step raises f.
  const std::function<double(const Eigen::VectorXd&)> f = [](const Eigen::VectorXd& z) {
    return z.squaredNorm();
  };
  const std::function<void(Eigen::VectorXd&)> identity = [](Eigen::VectorXd&) {};
  EXPECT_EQ(kinema::line_search(f, identity, Eigen::VectorXd::Zero(1),
                                Eigen::VectorXd::Ones(1), 10000.0),
            0.0);
}

TEST(EndEffectorsObjectiveAndGradient, ProjectionClampsEachAngleIntoItsLimits) {
  Skeleton skeleton = straight_chain(2);
  skeleton[0].xzx_min = Eigen::Vector3d(-10, -20, -30);
  skeleton[0].xzx_max = Eigen::Vector3d(10, 20, 30);
  std::function<double(const Eigen::VectorXd&)> f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> grad_f;
  std::function<void(Eigen::VectorXd&)> proj_z;
  kinema::end_effectors_objective_and_gradient(skeleton, Eigen::VectorXi::Constant(1, 1),
                                               Eigen::Vector3d(1, 1, 0), f, grad_f, proj_z);
  Eigen::VectorXd A(6);
  A << 50, -50, 5, 400, -400, 7;
  proj_z(A);
  Eigen::VectorXd expected(6);
  expected << 10, -20, 5, 400, -400, 7;
  EXPECT_EQ(A, expected);
}

TEST(EndEffectorsObjectiveAndGradient, ObjectiveIsSquaredDistanceOfTipToGoal) {
  // Rest tip of the two-bone chain is (2, 0, 0); goal (2, 3, 4) is 5 away.
  const Skeleton skeleton = straight_chain(2);
  std::function<double(const Eigen::VectorXd&)> f;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> grad_f;
  std::function<void(Eigen::VectorXd&)> proj_z;
  kinema::end_effectors_objective_and_gradient(skeleton, Eigen::VectorXi::Constant(1, 1),
                                               Eigen::Vector3d(2, 3, 4), f, grad_f, proj_z);
  EXPECT_NEAR(f(Eigen::VectorXd::Zero(6)), 25.0, 1e-12);
  // Bending bone 0 by θ (z) moves the tip along +y at 2 per radian: dE/dθ = 2·(−3)·2·π/180.
  EXPECT_NEAR(grad_f(Eigen::VectorXd::Zero(6))(1), -12.0 * M_PI / 180.0, 1e-6);
}

void expect_never_increasing(const std::vector<double>& history) {
  ASSERT_GE(history.size(), 2u);
  for (size_t i = 1; i < history.size(); ++i) EXPECT_LE(history[i], history[i - 1]) << "step " << i;
  EXPECT_LT(history.back(), history.front());
}

TEST(IkJob, SeedGradientDescentLowersTheObjectiveEveryIteration) {
  std::mt19937 rng(21);
  const Skeleton skeleton = kinema_test::random_chain(6, rng, true);
  const Eigen::VectorXi b = Eigen::VectorXi::Constant(1, 5);
  IkJob job = job_for(skeleton, b, reachable_targets(skeleton, b, rng), "pgd", 50);
  job.Run();
  EXPECT_EQ(job.objective_history.size(), static_cast<size_t>(job.iterations) + 1);
  for (size_t i = 1; i < job.objective_history.size(); ++i)
    EXPECT_LT(job.objective_history[i], job.objective_history[i - 1]) << "iteration " << i;
}

TEST(IkJob, LevenbergMarquardtNeverRaisesTheObjective) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 10; ++trial) {
    const Skeleton skeleton = kinema_test::random_tree(20, 3, rng, true);
    const Eigen::VectorXi b = kinema_test::leaves(skeleton);
    IkJob job = job_for(skeleton, b, reachable_targets(skeleton, b, rng), "lm", 100);
    job.Run();
    EXPECT_EQ(job.objective_history.size(), static_cast<size_t>(job.iterations) + 1);
    expect_never_increasing(job.objective_history);
  }
}

TEST(IkJob, EverySolverKeepsAnglesWithinLimits) {
  Skeleton skeleton = straight_chain(3);
  for (kinema::Bone& bone : skeleton) {
    bone.xzx_min = Eigen::Vector3d(-5, -10, -5);
    bone.xzx_max = Eigen::Vector3d(5, 20, 5);
  }
  // Straight up needs 90° of bend in all: far outside 3 × 20°.
  for (const std::string& solver : kinema::kIkSolverNames) {
    IkJob job = job_for(skeleton, Eigen::VectorXi::Constant(1, 2), Eigen::Vector3d(0, 3, 0.5),
                        solver, 200);
    job.Run();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d a = job.angles.segment<3>(3 * i);
      EXPECT_TRUE((a.array() >= skeleton[i].xzx_min.array()).all()) << solver << " bone " << i;
      EXPECT_TRUE((a.array() <= skeleton[i].xzx_max.array()).all()) << solver << " bone " << i;
    }
    // The goal pulls every bend to its upper limit.
    EXPECT_NEAR(job.angles(1), 20.0, 1e-6) << solver;
  }
}

TEST(IkJob, StartAnglesOutsideTheLimitsAreProjectedFirst) {
  Skeleton skeleton = straight_chain(2);
  skeleton[0].xzx = Eigen::Vector3d(0, 80, 0);
  skeleton[0].xzx_max = Eigen::Vector3d(0, 30, 0);
  skeleton[0].xzx_min = Eigen::Vector3d(0, -30, 0);
  IkJob job = job_for(skeleton, Eigen::VectorXi::Constant(1, 1), Eigen::Vector3d(2, 0, 0), "lm", 50);
  job.Run();
  EXPECT_LE(job.angles(1), 30.0);
  EXPECT_TRUE(job.converged);
}

TEST(IkJob, UnreachableGoalLeavesTheChainPointingAtIt) {
  // Four unit bones from the origin cannot reach a goal 20 away: the closest
  // reachable point is on the sphere of radius 4, towards the goal.
  const Skeleton skeleton = straight_chain(4);
  const Eigen::Vector3d goal = Eigen::Vector3d(4, 12, 3) * (20.0 / 13.0);
  for (const char* solver : {"lm", "pgd-analytic"}) {
    IkJob job = job_for(skeleton, Eigen::VectorXi::Constant(1, 3), goal, solver, 1000);
    job.Run();
    ASSERT_TRUE(job.angles.allFinite()) << solver;
    ASSERT_TRUE(std::isfinite(job.objective)) << solver;
    EXPECT_FALSE(job.converged) << solver;
    const Eigen::Vector3d tip = kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, job.angles),
                                                         Eigen::VectorXi::Constant(1, 3));
    EXPECT_LT((tip - 4.0 * goal.normalized()).norm(), 1e-3) << solver;
    EXPECT_NEAR(job.objective, 16.0 * 16.0, 1e-3) << solver;
  }
}

TEST(IkJob, LevenbergMarquardtReachesFourEffectorsOfATreeAtOnce) {
  std::mt19937 rng(23);
  const Skeleton skeleton = kinema_test::random_tree(24, 4, rng, true);
  const Eigen::VectorXi b = kinema_test::leaves(skeleton);
  ASSERT_EQ(b.size(), 4);
  const Eigen::VectorXd goals = reachable_targets(skeleton, b, rng);
  IkJob job = job_for(skeleton, b, goals, "lm", 200);
  job.Run();
  EXPECT_TRUE(job.converged);
  const Eigen::VectorXd tips = kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, job.angles), b);
  EXPECT_LT((tips - goals).norm(), 1e-5 * kinema_test::total_length(skeleton));
}

TEST(IkJob, SeedGradientDescentApproachesAReachableGoal) {
  const Skeleton skeleton = straight_chain(2);
  const Eigen::Vector3d goal(1.2, 1.2, 0.3);
  IkJob job = job_for(skeleton, Eigen::VectorXi::Constant(1, 1), goal, "pgd", 500);
  job.Run();
  EXPECT_LT(job.objective, 1e-6);
}

double reach_rate(const std::function<Skeleton(std::mt19937&)>& make, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  int reached = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Skeleton skeleton = make(rng);
    const Eigen::VectorXi b = kinema_test::leaves(skeleton);
    const Eigen::VectorXd goals = reachable_targets(skeleton, b, rng);
    IkJob job = job_for(skeleton, b, goals, "lm", 100);
    job.Run();
    const Eigen::VectorXd tips =
        kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, job.angles), b);
    if (job.converged && (tips - goals).norm() <= 1e-5 * kinema_test::total_length(skeleton))
      ++reached;
  }
  return static_cast<double>(reached) / trials;
}

TEST(IkJob, LevenbergMarquardtReachesReachableGoalsOnLimitedChains) {
  const double rate = reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_chain(10, rng, true); }, 300, 31);
  EXPECT_GE(rate, 0.99);
}

TEST(IkJob, LevenbergMarquardtReachesReachableGoalsOnFreeChains) {
  const double rate = reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_chain(10, rng, false); }, 300, 32);
  EXPECT_GE(rate, 0.99);
}

TEST(IkJob, LevenbergMarquardtReachesReachableGoalsOnLimitedTrees) {
  const double rate = reach_rate(
      [](std::mt19937& rng) { return kinema_test::random_tree(30, 3, rng, true); }, 200, 33);
  EXPECT_GE(rate, 0.99);
}

}  // namespace

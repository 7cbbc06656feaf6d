// Pole targets and chain lengths: the bend plane of a two-bone limb turns to
// the pole's side without costing the primary goal accuracy, and a chain
// length keeps every bone above the chain where it started.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "ik_test_rigs.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/ik_residual.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::IkJob;
using kinema::Skeleton;

// Joint of bone j in pose space: T_parent · rest_T_j · 0, by forward kinematics.
Eigen::Vector3d joint_of(const Skeleton& skeleton, int j) {
  kinema::Transforms T;
  kinema::forward_kinematics(skeleton, T);
  const Eigen::Affine3d parent =
      skeleton[j].parent < 0 ? Eigen::Affine3d::Identity() : T[skeleton[j].parent];
  return (parent * skeleton[j].rest_T).translation();
}

Eigen::Vector3d across(const Eigen::Vector3d& v, const Eigen::Vector3d& u) { return v - u * u.dot(v); }

// Degrees between the middle joint and the pole, seen along the root–tip line.
double pole_angle_deg(const Skeleton& limb, const Eigen::Vector3d& pole) {
  const Eigen::Vector3d root = joint_of(limb, 0), middle = joint_of(limb, 1);
  const Eigen::Vector3d tip = kinema::transformed_tips(limb, Eigen::VectorXi::Constant(1, 1));
  const Eigen::Vector3d u = (tip - root).normalized();
  const Eigen::Vector3d m = across(middle - root, u), p = across(pole - root, u);
  return std::atan2(m.cross(p).norm(), m.dot(p)) * 180.0 / M_PI;
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

TEST(IkResidual, PoleRowsAgreeWithCentralDifferences) {
  // Chains of 5 under a trunk: poles over the last 2, 3 and all 5 bones, so
  // that joints above the root, between root and middle, and below the middle
  // are all exercised.
  std::mt19937 rng(70);
  for (int trial = 0; trial < 20; ++trial) {
    const Skeleton chain = kinema_test::random_chain(7, rng, false);
    kinema::IkGoals goals;
    goals.effectors = Eigen::VectorXi::Constant(1, 6);
    goals.positions = Eigen::Vector3d::Zero();
    goals.position_weights = Eigen::VectorXd::Ones(1);
    goals.size = kinema_test::total_length(chain);
    goals.pole_root = {5, 4, 2};
    goals.pole_middle = {6, 5, 4};
    goals.pole_end = {6, 6, 6};
    for (int p = 0; p < 3; ++p) goals.poles.push_back(3.0 * random_unit(rng));
    kinema::IkResidual residual(chain, goals, true);
    ASSERT_EQ(residual.rows(), 12);
    const Eigen::VectorXd A = kinema_test::random_admissible_angles(chain, rng);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    residual.evaluate(A, r, &J);
    const double h = 1e-4;
    for (Eigen::Index j = 0; j < A.size(); ++j) {
      Eigen::VectorXd plus = A, minus = A, r_plus, r_minus;
      plus(j) += h;
      minus(j) -= h;
      residual.evaluate(plus, r_plus, nullptr);
      residual.evaluate(minus, r_minus, nullptr);
      const Eigen::VectorXd column = (r_plus - r_minus) / (2 * h);
      // Pole rows are differences of unit vectors scaled by 0.1·L; their
      // entries per degree are ~1e-3·L, central differences good to ~1e-10·L.
      EXPECT_LT((J.col(j).tail(9) - column.tail(9)).cwiseAbs().maxCoeff(), 1e-8 * goals.size) << "column " << j;
    }
  }
}

TEST(IkPole, TwoBoneLimbBendsTowardsThePoleWithin1Degree) {
  std::mt19937 rng(71);
  int tried = 0;
  while (tried < 100) {
    const Skeleton limb = kinema_test::random_chain(2, rng, false);
    const Eigen::VectorXi b = Eigen::VectorXi::Constant(1, 1);
    const Eigen::Vector3d goal =
        kinema::transformed_tips(kinema::copy_skeleton_at(limb, kinema_test::random_admissible_angles(limb, rng)), b);
    const Eigen::Vector3d root = joint_of(limb, 0);
    const Eigen::Vector3d pole = root + 1.5 * random_unit(rng);
    // A nearly straight limb, or a pole nearly on the root–goal line, has no
    // bend plane to speak of.
    const double reach = limb[0].length + limb[1].length;
    const Eigen::Vector3d u = (goal - root).normalized();
    if ((goal - root).norm() > 0.95 * reach || across(pole - root, u).norm() < 0.2) continue;
    ++tried;
    IkJob job;
    job.skeleton = &limb;
    job.effectors = b;
    job.targets = goal;
    job.poled = Eigen::VectorXi::Zero(1);
    job.poles = pole;
    job.Run();
    ASSERT_TRUE(job.converged) << "trial " << tried;
    EXPECT_LE(job.position_errors(0), 1e-5 * reach);
    EXPECT_LT(pole_angle_deg(kinema::copy_skeleton_at(limb, job.angles), pole), 1.0) << "trial " << tried;
  }
}

TEST(IkPole, PolesOnOppositeSidesBendTheLimbOppositeWays) {
  // Two unit bones from the origin along +x, goal (1.2, 0, 0): the elbow is on
  // the circle x = 0.6, radius 0.8; a pole at +y puts it at (0.6, 0.8, 0), at −y
  // at (0.6, −0.8, 0).
  Skeleton limb(2);
  limb[0].length = limb[1].length = 1.0;
  limb[1].parent = 0;
  limb[1].rest_T.translation() = Eigen::Vector3d(1, 0, 0);
  for (const double side : {1.0, -1.0}) {
    IkJob job;
    job.skeleton = &limb;
    job.effectors = Eigen::VectorXi::Constant(1, 1);
    job.targets = Eigen::Vector3d(1.2, 0, 0);
    job.poled = Eigen::VectorXi::Zero(1);
    job.poles = Eigen::Vector3d(0.5, 3.0 * side, 0);
    job.Run();
    ASSERT_TRUE(job.converged);
    const Eigen::Vector3d elbow = joint_of(kinema::copy_skeleton_at(limb, job.angles), 1);
    EXPECT_LT((elbow - Eigen::Vector3d(0.6, 0.8 * side, 0)).norm(), 1e-2) << "side " << side;
  }
}

TEST(IkPole, NeverCostsThePrimaryGoalsAccuracy) {
  // A 6-DoF goal fixes every angle of a two-bone limb's 6: the pole can only
  // be honoured where it already is, and the goal is still met exactly.
  std::mt19937 rng(72);
  for (int trial = 0; trial < 30; ++trial) {
    const Skeleton limb = kinema_test::random_chain(2, rng, true);
    const Skeleton goal_pose = kinema::copy_skeleton_at(limb, kinema_test::random_admissible_angles(limb, rng));
    kinema::Transforms T;
    kinema::forward_kinematics(goal_pose, T);
    const Eigen::Quaterniond frame((T[1] * goal_pose[1].rest_T).linear());
    IkJob job;
    job.skeleton = &limb;
    job.effectors = Eigen::VectorXi::Constant(1, 1);
    job.targets = kinema::transformed_tips(goal_pose, job.effectors);
    job.oriented = Eigen::VectorXi::Zero(1);
    job.orientations = Eigen::Vector4d(frame.w(), frame.x(), frame.y(), frame.z());
    IkJob without_pole = job;
    job.poled = Eigen::VectorXi::Zero(1);
    job.poles = joint_of(limb, 0) + 2.0 * random_unit(rng);
    job.Run();
    without_pole.Run();
    EXPECT_EQ(job.converged, without_pole.converged) << "trial " << trial;
    if (without_pole.converged) {
      EXPECT_LE(job.objective, job.tolerance * std::pow(kinema_test::total_length(limb), 2));
      EXPECT_LE(job.orientation_errors_deg(0), 0.01);
    }
  }
}

TEST(IkChain, MovesOnlyTheLastNBones) {
  std::mt19937 rng(73);
  int reached = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Skeleton chain = kinema_test::random_chain(6, rng, true);
    chain = kinema::copy_skeleton_at(chain, kinema_test::random_admissible_angles(chain, rng));
    // A goal the last two bones reach on their own.
    Eigen::VectorXd goal_angles = kinema::skeleton_angles(chain);
    goal_angles.tail(6) = kinema_test::random_admissible_angles(chain, rng).tail(6);
    IkJob job;
    job.skeleton = &chain;
    job.effectors = Eigen::VectorXi::Constant(1, 5);
    job.targets = kinema::transformed_tips(kinema::copy_skeleton_at(chain, goal_angles), job.effectors);
    job.chain_lengths = Eigen::VectorXi::Constant(1, 2);
    job.Run();
    EXPECT_EQ(job.angles.head(12), kinema::skeleton_angles(chain).head(12)) << "trial " << trial;
    if (job.converged) ++reached;
  }
  EXPECT_GE(reached, 49);
}

TEST(IkChain, KeepsBonesAboveTheChainEvenWhenTheGoalIsOutOfItsReach) {
  std::mt19937 rng(74);
  const Skeleton chain = kinema_test::random_chain(5, rng, false);
  IkJob job;
  job.skeleton = &chain;
  job.effectors = Eigen::VectorXi::Constant(1, 4);
  job.targets = Eigen::Vector3d(-20, 5, 3);
  job.chain_lengths = Eigen::VectorXi::Constant(1, 3);
  job.Run();
  EXPECT_FALSE(job.converged);
  EXPECT_EQ(job.angles.head(6), Eigen::VectorXd::Zero(6));
  EXPECT_GT(job.angles.tail(9).cwiseAbs().maxCoeff(), 1.0);
}

TEST(IkChain, EachEffectorOfATreeMovesOnlyItsOwnChain) {
  // A trunk of 4 bones and 3 branches of 4: chains of 2 and 3 on two
  // branches leave the trunk, the third branch and the chains' upper bones.
  std::mt19937 rng(75);
  const Skeleton tree = kinema_test::random_tree(16, 3, rng, true);
  const Eigen::VectorXi leaves = kinema_test::leaves(tree);
  ASSERT_EQ(leaves.size(), 3);
  const Eigen::VectorXi b = leaves.head(2);
  std::vector<bool> in_chain(tree.size(), false);
  Eigen::VectorXi lengths(2);
  lengths << 2, 3;
  Eigen::VectorXd goal_angles = kinema::skeleton_angles(tree);
  const Eigen::VectorXd random = kinema_test::random_admissible_angles(tree, rng);
  for (int e = 0; e < 2; ++e)
    for (int bone = b(e), n = 0; n < lengths(e); bone = tree[bone].parent, ++n) {
      in_chain[bone] = true;
      goal_angles.segment<3>(3 * bone) = random.segment<3>(3 * bone);
    }
  IkJob job;
  job.skeleton = &tree;
  job.effectors = b;
  job.targets = kinema::transformed_tips(kinema::copy_skeleton_at(tree, goal_angles), b);
  job.chain_lengths = lengths;
  job.max_iterations = 200;
  job.Run();
  EXPECT_TRUE(job.converged);
  for (size_t bone = 0; bone < tree.size(); ++bone) {
    if (!in_chain[bone]) {
      EXPECT_EQ(job.angles.segment<3>(3 * bone), Eigen::Vector3d::Zero()) << "bone " << bone;
    }
  }
}

}  // namespace

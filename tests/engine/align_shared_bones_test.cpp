// The start that turns the bones shared by every effector towards the goals:
// exact on a rigid turn, limits respected, and the cases that leave the
// angles as they are.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "ik_test_rigs.h"
#include "kinema/runtime/align_shared_bones.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/transformed_tips.h"

namespace {

using kinema::Skeleton;

// A root with two branches of two bones, unlimited.
Skeleton two_branch_tree(std::mt19937& rng) { return kinema_test::random_tree(5, 2, rng, false); }

kinema::IkGoals goals_at(const Skeleton& skeleton, const Eigen::VectorXi& effectors,
                         const Eigen::VectorXd& positions) {
  kinema::IkGoals goals;
  goals.effectors = effectors;
  goals.positions = positions;
  goals.position_weights = Eigen::VectorXd::Ones(effectors.size());
  goals.size = kinema_test::total_length(skeleton);
  return goals;
}

// align_shared_bones with the joint frames it needs, posed at A.
Eigen::VectorXd align(const Skeleton& skeleton, const kinema::IkGoals& goals, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi, const Eigen::VectorXd& A) {
  kinema::KinematicsWorkspace work(skeleton);
  kinema::pose_joint_frames(skeleton, A, work);
  return kinema::align_shared_bones(skeleton, goals, lo, hi, A, work);
}

Eigen::VectorXd unlimited(const Skeleton& skeleton, double sign) {
  return Eigen::VectorXd::Constant(3 * static_cast<Eigen::Index>(skeleton.size()),
                                   sign * std::numeric_limits<double>::infinity());
}

TEST(AlignSharedBones, TurnsTheRootOntoGoalsThatAreTheRestTipsTurnedAboutItsJoint) {
  std::mt19937 rng(5);
  const Skeleton skeleton = two_branch_tree(rng);
  const Eigen::VectorXi effectors = kinema_test::leaves(skeleton);
  ASSERT_EQ(effectors.size(), 2);
  // The branches bend, so that the tips and the root's joint are not on a line.
  Eigen::VectorXd A = Eigen::VectorXd::Zero(3 * 5);
  A(3 * effectors(0) + 1) = 40;
  A(3 * effectors(1) + 1) = -55;
  const Skeleton posed = kinema::copy_skeleton_at(skeleton, A);
  const Eigen::VectorXd tips = kinema::transformed_tips(posed, effectors);
  const Eigen::Vector3d pivot = skeleton[0].rest_T.translation();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(1.9, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  Eigen::VectorXd goal_positions(6);
  for (int e = 0; e < 2; ++e)
    goal_positions.segment<3>(3 * e) = pivot + turn * (tips.segment<3>(3 * e) - pivot);
  const kinema::IkGoals goals = goals_at(skeleton, effectors, goal_positions);

  const Eigen::VectorXd aligned =
      align(skeleton, goals, unlimited(skeleton, -1), unlimited(skeleton, 1), A);
  const Eigen::VectorXd reached = kinema::transformed_tips(kinema::copy_skeleton_at(skeleton, aligned), effectors);
  EXPECT_LE((reached - goal_positions).norm(), 1e-12 * goals.size);
  // Only the shared bones turn; the branches keep their angles.
  for (int i = 3; i < 15; ++i) EXPECT_EQ(aligned(i), A(i)) << i;
}

TEST(AlignSharedBones, KeepsTheTurnedAnglesWithinTheLimits) {
  std::mt19937 rng(6);
  Skeleton skeleton = two_branch_tree(rng);
  const Eigen::VectorXi effectors = kinema_test::leaves(skeleton);
  const Eigen::VectorXd A = Eigen::VectorXd::Zero(15);
  const Eigen::VectorXd tips = kinema::transformed_tips(skeleton, effectors);
  const Eigen::Vector3d pivot = skeleton[0].rest_T.translation();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(2.5, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  Eigen::VectorXd goal_positions(6);
  for (int e = 0; e < 2; ++e)
    goal_positions.segment<3>(3 * e) = pivot + turn * (tips.segment<3>(3 * e) - pivot);
  const kinema::IkGoals goals = goals_at(skeleton, effectors, goal_positions);
  Eigen::VectorXd lo = unlimited(skeleton, -1), hi = unlimited(skeleton, 1);
  lo.head<3>() = Eigen::Vector3d(-10, -20, -30);
  hi.head<3>() = Eigen::Vector3d(10, 20, 30);

  const Eigen::VectorXd aligned = align(skeleton, goals, lo, hi, A);
  EXPECT_TRUE((aligned.head<3>().array() >= lo.head<3>().array()).all());
  EXPECT_TRUE((aligned.head<3>().array() <= hi.head<3>().array()).all());
  EXPECT_NE(aligned.head<3>(), A.head<3>());
}

TEST(AlignSharedBones, LeavesTheAnglesWithOneEffectorOrNoPositionWeight) {
  std::mt19937 rng(7);
  const Skeleton skeleton = two_branch_tree(rng);
  const Eigen::VectorXi effectors = kinema_test::leaves(skeleton);
  const Eigen::VectorXd A = kinema_test::random_admissible_angles(skeleton, rng);
  const Eigen::VectorXd far = Eigen::VectorXd::Constant(6, 3.0);
  const Eigen::VectorXd lo = unlimited(skeleton, -1), hi = unlimited(skeleton, 1);

  const kinema::IkGoals one = goals_at(skeleton, effectors.head(1), far.head(3));
  EXPECT_EQ(align(skeleton, one, lo, hi, A), A);

  kinema::IkGoals weightless = goals_at(skeleton, effectors, far);
  weightless.position_weights.setZero();
  EXPECT_EQ(align(skeleton, weightless, lo, hi, A), A);
}

TEST(AlignSharedBones, LeavesTheAnglesWhenNoBoneMovesEveryEffector) {
  // Two roots, one effector each.
  Skeleton skeleton(2);
  skeleton[0].length = skeleton[1].length = 1.0;
  skeleton[1].rest_T.translation() = Eigen::Vector3d(0, 2, 0);
  const Eigen::VectorXi effectors = Eigen::Vector2i(0, 1);
  const kinema::IkGoals goals = goals_at(skeleton, effectors, Eigen::VectorXd::Constant(6, -1.0));
  const Eigen::VectorXd A = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(align(skeleton, goals, unlimited(skeleton, -1), unlimited(skeleton, 1), A), A);
}

}  // namespace

// IK on the course rigs (third-party, ../shared/assets/course): the analytic
// Jacobian against central differences, and the default solver reaching goals
// that some admissible pose reaches.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "ik_test_rigs.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/transformed_tips.h"
#include "test_assets.h"

namespace {

using kinema::Skeleton;

Eigen::VectorXi effectors_of(const kinema::Model& model) {
  return Eigen::Map<const Eigen::VectorXi>(model.ik_effectors.data(),
                                           static_cast<Eigen::Index>(model.ik_effectors.size()));
}

void expect_jacobian_agrees(const kinema::Model& model) {
  std::mt19937 rng(41);
  // Every bone's tip, so that every column is exercised.
  Eigen::VectorXi b(model.skeleton.size());
  for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = static_cast<int>(i);
  const double scale = kinema_test::total_length(model.skeleton) * M_PI / 180.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Skeleton posed =
        kinema::copy_skeleton_at(model.skeleton, kinema_test::random_admissible_angles(model.skeleton, rng));
    Eigen::MatrixXd J;
    kinema::analytic_kinematics_jacobian(posed, b, J);
    const double h = 1e-4;
    const Eigen::VectorXd A = kinema::skeleton_angles(posed);
    for (Eigen::Index j = 0; j < A.size(); ++j) {
      Eigen::VectorXd plus = A, minus = A;
      plus(j) += h;
      minus(j) -= h;
      const Eigen::VectorXd column =
          (kinema::transformed_tips(kinema::copy_skeleton_at(posed, plus), b) -
           kinema::transformed_tips(kinema::copy_skeleton_at(posed, minus), b)) / (2 * h);
      EXPECT_LT((J.col(j) - column).cwiseAbs().maxCoeff(), 1e-8 * scale) << "column " << j;
    }
  }
}

double reach_rate(const kinema::Model& model, int trials) {
  std::mt19937 rng(42);
  const Eigen::VectorXi b = effectors_of(model);
  const double size = kinema_test::total_length(model.skeleton);
  int reached = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd goals = kinema::transformed_tips(
        kinema::copy_skeleton_at(model.skeleton, kinema_test::random_admissible_angles(model.skeleton, rng)),
        b);
    kinema::IkJob job;
    job.skeleton = &model.skeleton;
    job.effectors = b;
    job.targets = goals;
    job.Run();
    const Eigen::VectorXd tips =
        kinema::transformed_tips(kinema::copy_skeleton_at(model.skeleton, job.angles), b);
    if (job.converged && (tips - goals).norm() <= 1e-5 * size) ++reached;
  }
  return static_cast<double>(reached) / trials;
}

// Share of goals that fix both the tip and the frame T_b · rest_T_b of the
// rig's effector, taken from random admissible poses, that the default solver
// reaches from the rest pose: tips within 1e-5 of the model size, frames within
// 0.01°.
double six_dof_reach_rate(const kinema::Model& model, int trials) {
  std::mt19937 rng(43);
  const Eigen::VectorXi b = effectors_of(model);
  const double size = kinema_test::total_length(model.skeleton);
  int reached = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Skeleton goal_pose =
        kinema::copy_skeleton_at(model.skeleton, kinema_test::random_admissible_angles(model.skeleton, rng));
    kinema::Transforms T;
    kinema::forward_kinematics(goal_pose, T);
    kinema::IkJob job;
    job.skeleton = &model.skeleton;
    job.effectors = b;
    job.targets = kinema::transformed_tips(goal_pose, b);
    job.oriented.resize(b.size());
    job.orientations.resize(4 * b.size());
    for (Eigen::Index e = 0; e < b.size(); ++e) {
      const Eigen::Quaterniond frame((T[b(e)] * goal_pose[b(e)].rest_T).linear());
      job.oriented(e) = static_cast<int>(e);
      job.orientations.segment<4>(4 * e) = Eigen::Vector4d(frame.w(), frame.x(), frame.y(), frame.z());
    }
    job.Run();
    if (job.converged && job.position_errors.maxCoeff() <= 1e-5 * size &&
        job.orientation_errors_deg.maxCoeff() <= 0.01)
      ++reached;
  }
  return static_cast<double>(reached) / trials;
}

TEST(IkCourseRig, DefaultSolverReachesReachable6DofGoalsOnRobotArm) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  EXPECT_GE(six_dof_reach_rate(kinema::load_course_rig(path), 1000), 0.99);
}

TEST(IkCourseRig, DefaultSolverReachesReachable6DofGoalsOnIkeaLamp) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  EXPECT_GE(six_dof_reach_rate(kinema::load_course_rig(path), 1000), 0.99);
}

TEST(IkCourseRig, AnalyticJacobianAgreesWithCentralDifferencesOnRobotArm) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  expect_jacobian_agrees(kinema::load_course_rig(path));
}

TEST(IkCourseRig, AnalyticJacobianAgreesWithCentralDifferencesOnIkeaLamp) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  expect_jacobian_agrees(kinema::load_course_rig(path));
}

TEST(IkCourseRig, DefaultSolverReachesReachableGoalsOnRobotArm) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.json");
  EXPECT_GE(reach_rate(kinema::load_course_rig(path), 1000), 0.99);
}

TEST(IkCourseRig, DefaultSolverReachesReachableGoalsOnIkeaLamp) {
  REQUIRE_SHARED_ASSET(path, "course/ikea-lamp.json");
  EXPECT_GE(reach_rate(kinema::load_course_rig(path), 1000), 0.99);
}

}  // namespace

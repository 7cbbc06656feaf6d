// Validity of IkJob: each rejection rule listed in ik_job.h, one test each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ik_test_rigs.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"

namespace {

using kinema::IkJob;
using kinema::Skeleton;

class IkJobValidity : public ::testing::Test {
 protected:
  IkJobValidity() : skeleton(kinema_test::two_unit_bones()) {
    job.skeleton = &skeleton;
    job.effectors = Eigen::VectorXi::Constant(1, 1);
    job.targets = Eigen::Vector3d(1, 1, 0);
  }
  // The job throws kinema::Error naming `place`, from Validate() and from Run(),
  // and Run() leaves the outputs as they were.
  void expect_rejected(const std::string& place) {
    try {
      job.Validate();
      ADD_FAILURE() << "Validate() accepted the job";
    } catch (const kinema::Error& e) {
      EXPECT_EQ(e.place().rfind(place, 0), 0u) << e.what();
    }
    job.angles = Eigen::VectorXd::Constant(1, 42.0);
    EXPECT_THROW(job.Run(), kinema::Error);
    EXPECT_EQ(job.angles, Eigen::VectorXd::Constant(1, 42.0));
  }
  Skeleton skeleton;
  IkJob job;
};

TEST_F(IkJobValidity, AcceptsAWellFormedJob) {
  EXPECT_NO_THROW(job.Validate());
  EXPECT_NO_THROW(job.Run());
  EXPECT_EQ(job.angles.size(), 6);
}

TEST_F(IkJobValidity, RejectsANullSkeleton) {
  job.skeleton = nullptr;
  expect_rejected("skeleton");
}

TEST_F(IkJobValidity, RejectsAnEmptySkeleton) {
  skeleton.clear();
  expect_rejected("skeleton");
}

TEST_F(IkJobValidity, RejectsAParentCycle) {
  skeleton[0].parent = 1;
  expect_rejected("bone");
}

TEST_F(IkJobValidity, RejectsAParentOutOfRange) {
  skeleton[1].parent = 7;
  expect_rejected("bone");
}

TEST_F(IkJobValidity, RejectsNoEffectors) {
  job.effectors.resize(0);
  job.targets.resize(0);
  expect_rejected("effectors");
}

TEST_F(IkJobValidity, RejectsAnEffectorPastTheLastBone) {
  job.effectors(0) = 2;
  expect_rejected("effectors[0]");
}

TEST_F(IkJobValidity, RejectsANegativeEffector) {
  job.effectors(0) = -1;
  expect_rejected("effectors[0]");
}

TEST_F(IkJobValidity, RejectsTargetsOfTheWrongSize) {
  job.targets = Eigen::VectorXd::Zero(4);
  expect_rejected("targets");
}

TEST_F(IkJobValidity, RejectsANonFiniteTarget) {
  job.targets(2) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected("targets");
}

TEST_F(IkJobValidity, RejectsAnUnknownSolver) {
  job.solver = "newton";
  expect_rejected("solver");
}

TEST_F(IkJobValidity, RejectsZeroIterations) {
  job.max_iterations = 0;
  expect_rejected("max_iterations");
}

TEST_F(IkJobValidity, RejectsMoreThanAMillionIterations) {
  job.max_iterations = 1000001;
  expect_rejected("max_iterations");
}

TEST_F(IkJobValidity, RejectsANegativeTolerance) {
  job.tolerance = -1e-9;
  expect_rejected("tolerance");
}

TEST_F(IkJobValidity, RejectsANonFiniteTolerance) {
  job.tolerance = std::numeric_limits<double>::infinity();
  expect_rejected("tolerance");
}

TEST_F(IkJobValidity, RejectsANaNLimit) {
  skeleton[1].xzx_max(2) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected("bone 1");
}

TEST_F(IkJobValidity, RejectsAMinimumAboveTheMaximum) {
  skeleton[0].xzx_min(1) = 10.0;
  skeleton[0].xzx_max(1) = 5.0;
  expect_rejected("bone 0");
}

TEST_F(IkJobValidity, RejectsNonFiniteStartAngles) {
  skeleton[1].xzx(0) = std::numeric_limits<double>::infinity();
  expect_rejected("bone 1");
}

// The goals beyond tip positions (orientations, weights, chain lengths, poles).
class IkJobGoalsValidity : public IkJobValidity {
 protected:
  IkJobGoalsValidity() {
    job.oriented = Eigen::VectorXi::Constant(1, 0);
    job.orientations = Eigen::Vector4d(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
    job.weights = Eigen::Vector2d(1.0, 0.5);
    job.chain_lengths = Eigen::VectorXi::Constant(1, 2);
    job.poled = Eigen::VectorXi::Constant(1, 0);
    job.poles = Eigen::Vector3d(0, 0, 1);
  }
};

TEST_F(IkJobGoalsValidity, AcceptsOrientationWeightsChainLengthAndPole) {
  EXPECT_NO_THROW(job.Validate());
  EXPECT_NO_THROW(job.Run());
  EXPECT_EQ(job.position_errors.size(), 1);
  EXPECT_EQ(job.orientation_errors_deg.size(), 1);
}

TEST_F(IkJobGoalsValidity, RejectsAnOrientedIndexPastTheEffectors) {
  job.oriented(0) = 1;
  expect_rejected("oriented[0]");
}

TEST_F(IkJobGoalsValidity, RejectsAnEffectorOrientedTwice) {
  job.oriented = Eigen::VectorXi::Zero(2);
  job.orientations = Eigen::Vector<double, 8>(1, 0, 0, 0, 1, 0, 0, 0);
  expect_rejected("oriented[1]");
}

TEST_F(IkJobGoalsValidity, RejectsOrientationsOfTheWrongSize) {
  job.orientations = Eigen::Vector3d(1, 0, 0);
  expect_rejected("orientations");
}

TEST_F(IkJobGoalsValidity, RejectsANonUnitQuaternion) {
  job.orientations = Eigen::Vector4d(1, 1, 0, 0);
  expect_rejected("orientations[0]");
}

TEST_F(IkJobGoalsValidity, RejectsAZeroQuaternion) {
  job.orientations = Eigen::Vector4d::Zero();
  expect_rejected("orientations[0]");
}

TEST_F(IkJobGoalsValidity, RejectsANaNQuaternion) {
  job.orientations(2) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected("orientations[0]");
}

TEST_F(IkJobGoalsValidity, RejectsWeightsOfTheWrongSize) {
  job.weights = Eigen::VectorXd::Ones(1);
  expect_rejected("weights");
}

TEST_F(IkJobGoalsValidity, RejectsANegativeWeight) {
  job.weights(1) = -0.25;
  expect_rejected("weights[1]");
}

TEST_F(IkJobGoalsValidity, RejectsANaNWeight) {
  job.weights(0) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected("weights[0]");
}

TEST_F(IkJobGoalsValidity, RejectsChainLengthsOfTheWrongSize) {
  job.chain_lengths = Eigen::VectorXi::Ones(2);
  expect_rejected("chain_lengths");
}

TEST_F(IkJobGoalsValidity, RejectsAChainLongerThanTheWayToTheRoot) {
  job.chain_lengths(0) = 3;  // bone 1 has 2 bones up to its root
  expect_rejected("chain_lengths[0]");
}

TEST_F(IkJobGoalsValidity, RejectsANegativeChainLength) {
  job.chain_lengths(0) = -1;
  expect_rejected("chain_lengths[0]");
}

TEST_F(IkJobGoalsValidity, RejectsAPoleIndexPastTheEffectors) {
  job.poled(0) = 2;
  expect_rejected("poled[0]");
}

TEST_F(IkJobGoalsValidity, RejectsPolesOfTheWrongSize) {
  job.poles = Eigen::Vector2d(0, 1);
  expect_rejected("poles");
}

TEST_F(IkJobGoalsValidity, RejectsANonFinitePole) {
  job.poles(1) = std::numeric_limits<double>::infinity();
  expect_rejected("poles");
}

TEST_F(IkJobGoalsValidity, RejectsAPoleOnAChainOfOneBone) {
  job.chain_lengths(0) = 1;
  expect_rejected("poled[0]");
}

TEST_F(IkJobGoalsValidity, RejectsGoalsBeyondPositionsForTheSeedSolver) {
  job.solver = "pgd";
  expect_rejected("solver");
}

TEST_F(IkJobGoalsValidity, RejectsAnOrientationForTheAnalyticGradientDescent) {
  job.weights.resize(0);
  job.chain_lengths.resize(0);
  job.poled.resize(0);
  job.poles.resize(0);
  job.solver = "pgd-analytic";
  expect_rejected("solver");
}

TEST(IkSolverNames, ListsTheSeedMethodAndTheDefault) {
  const IkJob job;
  EXPECT_EQ(job.solver, "lm");
  EXPECT_NE(std::find(kinema::kIkSolverNames.begin(), kinema::kIkSolverNames.end(), "lm"),
            kinema::kIkSolverNames.end());
  EXPECT_NE(std::find(kinema::kIkSolverNames.begin(), kinema::kIkSolverNames.end(), "pgd"),
            kinema::kIkSolverNames.end());
}

}  // namespace

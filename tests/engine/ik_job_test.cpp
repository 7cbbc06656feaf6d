// Validity of IkJob: each rejection rule listed in ik_job.h, one test each.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"

namespace {

using kinema::IkJob;
using kinema::Skeleton;

Skeleton two_bones() {
  Skeleton skeleton(2);
  skeleton[0].length = 1.0;
  skeleton[1].parent = 0;
  skeleton[1].length = 1.0;
  skeleton[1].rest_T.translation() = Eigen::Vector3d(1, 0, 0);
  return skeleton;
}

class IkJobValidity : public ::testing::Test {
 protected:
  IkJobValidity() : skeleton(two_bones()) {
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

TEST(IkSolverNames, ListsTheSeedMethodAndTheDefault) {
  const IkJob job;
  EXPECT_EQ(job.solver, "lm");
  EXPECT_NE(std::find(kinema::kIkSolverNames.begin(), kinema::kIkSolverNames.end(), "lm"),
            kinema::kIkSolverNames.end());
  EXPECT_NE(std::find(kinema::kIkSolverNames.begin(), kinema::kIkSolverNames.end(), "pgd"),
            kinema::kIkSolverNames.end());
}

}  // namespace

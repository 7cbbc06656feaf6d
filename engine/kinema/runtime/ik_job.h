#pragma once
// Inverse kinematics for several end effectors at once (SPEC §3), as a job.
//
// Solvers, chosen by name:
//   "pgd"  the course's projected gradient descent with the finite-difference
//          Jacobian and the halving line search, exactly as the seed describes
//   "lm"   (default) Levenberg–Marquardt (damped Gauss–Newton) on the analytic
//          Jacobian, with joint limits by projection; unreachable targets settle
//          at the closest reachable pose, never NaN
// (kIkSolverNames lists every name; ik_job.cpp documents each one's details.)
//
// Validate() rejects, with a kinema::Error naming the rule:
//   - a null skeleton or an empty one
//   - effectors.size() == 0, or an effector index outside [0, #bones)
//   - targets.size() != 3·effectors.size(), or a non-finite target
//   - an unknown solver name
//   - max_iterations < 1 or > 1e6
//   - a bone whose xzx_min > xzx_max on some angle, or non-finite start angles
// Run() validates first and writes nothing when invalid.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

extern const std::vector<std::string> kIkSolverNames;

struct IkJob {
  // Inputs
  const Skeleton* skeleton = nullptr;  // rest frames, limits, start angles (degrees)
  Eigen::VectorXi effectors;           // #k bones whose tips are constrained
  Eigen::VectorXd targets;             // 3·#k goal positions, pose space
  std::string solver = "lm";
  int max_iterations = 100;
  double tolerance = 1e-12;            // stop when E(a) ≤ tolerance · (model size)²

  // Outputs
  Eigen::VectorXd angles;  // 3·#bones solved angles, within limits
  double objective = 0.0;  // E at the solution
  int iterations = 0;      // iterations taken
  bool converged = false;  // E reached the tolerance

  void Validate() const;
  void Run();
};

}  // namespace kinema

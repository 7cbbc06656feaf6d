#pragma once
// Inverse kinematics for several end effectors at once (SPEC §3), as a job.
//
// Solvers, chosen by name (kIkSolverNames lists them all):
//   "lm"            (default) Levenberg–Marquardt (damped Gauss–Newton) on the
//                   analytic Jacobian, Nielsen damping, joint limits through an
//                   active set and clamping; accepts only decreasing steps;
//                   unreachable targets settle at the closest reachable pose,
//                   never NaN; restarts from random admissible angles out of
//                   local minima (levenberg_marquardt.h)
//   "pgd"           the seed's projected gradient descent, exactly: the
//                   finite-difference Jacobian (kinematics_jacobian.h) and the
//                   halving line search from max_step 10000
//                   (projected_gradient_descent.h, line_search.h)
//   "pgd-analytic"  the same descent with the analytic Jacobian
//                   (analytic_kinematics_jacobian.h): same path, cheaper steps
// Every solver starts from the skeleton's angles projected into the limits and
// stops once E(a) ≤ tolerance · L², where L is the model size, the sum of the
// bone lengths (1 when that sum is 0), so that the tolerance means the same on
// rigs of any scale.
//
// Validate() rejects, with a kinema::Error naming the rule:
//   - a null skeleton or an empty one
//   - a parent index out of range or a parent cycle
//   - effectors.size() == 0, or an effector index outside [0, #bones)
//   - targets.size() != 3·effectors.size(), or a non-finite target
//   - an unknown solver name
//   - max_iterations < 1 or > 1e6
//   - a negative or non-finite tolerance
//   - a NaN limit, a bone whose xzx_min > xzx_max on some angle, or non-finite
//     start angles
// Run() validates first and writes nothing when invalid.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

extern const std::vector<std::string> kIkSolverNames;  // "lm", "pgd", "pgd-analytic"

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
  std::vector<double> objective_history;  // 1 + iterations: E at the start, after each iteration

  void Validate() const;
  void Run();
};

}  // namespace kinema

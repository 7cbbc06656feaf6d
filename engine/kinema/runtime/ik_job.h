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
// Beyond tip positions (SPEC §3), for "lm" only (the seed's PGD stays the
// seed's position-only problem):
//   orientations   an effector's frame T_b · rest_T_b turned to a goal rotation;
//                  E gains w_r · L² · θ², θ the angle (radians) between the
//                  frame and its goal (ik_residual.h)
//   weights        per effector, position weight w_p and rotation weight w_r
//                  (E = Σ w_p ‖x − q‖² + …); w_p = 0 leaves the position free
//   chain_lengths  N > 0: the effector and its N − 1 nearest ancestors are its
//                  chain (Blender's chain count); 0: every ancestor. Bones in
//                  no effector's chain keep their start angles
//   poles          the chain's bend plane (its top joint, the joint of its
//                  bone N/2 from the top, the effector's tip) turns towards a
//                  pole point, as a secondary goal that never costs the primary
//                  goals accuracy (levenberg_marquardt.h)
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
//   - an oriented or poled index outside [0, #k) or given twice
//   - orientations.size() != 4·oriented.size(), a non-finite quaternion, or one
//     whose norm is off 1 by more than 1e-4 (it is normalised before use)
//   - weights neither empty nor 2·#k long, or a negative or non-finite weight
//   - chain_lengths neither empty nor #k long, or a length below 0 or above the
//     number of bones from the effector up to its root
//   - poles.size() != 3·poled.size(), a non-finite pole, or a pole on an
//     effector whose chain has fewer than 2 bones (no middle joint)
//   - orientations, weights, chain lengths or poles with a solver other than "lm"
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
  // Optional goals (empty: none)
  Eigen::VectorXi oriented;            // #o indices into effectors whose frame is turned to a goal
  Eigen::VectorXd orientations;        // 4·#o unit quaternions w, x, y, z: goal rotations, pose space
  Eigen::VectorXd weights;             // empty (all 1) or 2·#k: w_p, w_r per effector
  Eigen::VectorXi chain_lengths;       // empty (every ancestor) or #k bones per chain, 0: every ancestor
  Eigen::VectorXi poled;               // #p indices into effectors whose chain bends towards a pole
  Eigen::VectorXd poles;               // 3·#p pole points, pose space

  // Outputs
  Eigen::VectorXd angles;  // 3·#bones solved angles, within limits
  double objective = 0.0;  // E at the solution
  int iterations = 0;      // iterations taken
  bool converged = false;  // E reached the tolerance
  std::vector<double> objective_history;  // 1 + iterations: E at the start, after each iteration
  Eigen::VectorXd position_errors;         // #k ‖x_b − q‖ at the solution, model units
  Eigen::VectorXd orientation_errors_deg;  // #k angle of each frame to its goal, degrees; NaN: no goal

  void Validate() const;
  void Run();
};

}  // namespace kinema

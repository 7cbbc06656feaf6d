#include "kinema/runtime/ik_job.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/end_effectors_objective_and_gradient.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_residual.h"
#include "kinema/runtime/levenberg_marquardt.h"
#include "kinema/runtime/parents_first_order.h"
#include "kinema/runtime/projected_gradient_descent.h"

namespace kinema {

const std::vector<std::string> kIkSolverNames = {"lm", "pgd", "pgd-analytic"};

namespace {

Error ik_error(const std::string& place, const std::string& problem) {
  return Error("ik", place, problem);
}

// Each value of `indices` in [0, count), none twice.
void check_effector_indices(const Eigen::VectorXi& indices, const Eigen::Index count,
                            const std::string& name) {
  std::vector<bool> seen(count, false);
  for (Eigen::Index i = 0; i < indices.size(); ++i) {
    const std::string place = name + "[" + std::to_string(i) + "]";
    if (indices(i) < 0 || indices(i) >= count)
      throw ik_error(place, "effector " + std::to_string(indices(i)) + " outside [0, " +
                                std::to_string(count) + ")");
    if (seen[indices(i)])
      throw ik_error(place, "effector " + std::to_string(indices(i)) + " given twice");
    seen[indices(i)] = true;
  }
}

// Bones from `bone` up to its root.
int depth_of(const Skeleton& skeleton, int bone) {
  int depth = 0;
  for (; bone >= 0; bone = skeleton[bone].parent) ++depth;
  return depth;
}

// The chain of effector e, bottom-up: the effector first, then its ancestors,
// `length` bones (0: up to the root).
std::vector<int> chain_of(const Skeleton& skeleton, int bone, const int length) {
  std::vector<int> chain;
  for (; bone >= 0 && (length == 0 || static_cast<int>(chain.size()) < length);
       bone = skeleton[bone].parent)
    chain.push_back(bone);
  return chain;
}

}  // namespace

void IkJob::Validate() const {
  if (!skeleton) throw ik_error("skeleton", "no skeleton given");
  if (skeleton->empty()) throw ik_error("skeleton", "the skeleton has no bones");
  parents_first_order(*skeleton);
  const Eigen::Index bones = static_cast<Eigen::Index>(skeleton->size());
  if (effectors.size() == 0) throw ik_error("effectors", "no end effector given");
  for (Eigen::Index e = 0; e < effectors.size(); ++e)
    if (effectors(e) < 0 || effectors(e) >= bones)
      throw ik_error("effectors[" + std::to_string(e) + "]",
                     "bone " + std::to_string(effectors(e)) + " outside [0, " +
                         std::to_string(bones) + ")");
  if (targets.size() != 3 * effectors.size())
    throw ik_error("targets", std::to_string(targets.size()) + " values for " +
                                  std::to_string(effectors.size()) +
                                  " effectors (3 per effector expected)");
  if (!targets.allFinite()) throw ik_error("targets", "a target coordinate is not finite");
  if (std::find(kIkSolverNames.begin(), kIkSolverNames.end(), solver) == kIkSolverNames.end()) {
    std::string known;
    for (const std::string& name : kIkSolverNames) known += (known.empty() ? "" : ", ") + name;
    throw ik_error("solver", "unknown solver \"" + solver + "\" (known: " + known + ")");
  }
  if (max_iterations < 1 || max_iterations > 1000000)
    throw ik_error("max_iterations",
                   std::to_string(max_iterations) + " outside [1, 1000000]");
  if (!std::isfinite(tolerance) || tolerance < 0.0)
    throw ik_error("tolerance", "must be finite and non-negative");
  for (Eigen::Index i = 0; i < bones; ++i) {
    const Bone& bone = (*skeleton)[i];
    const std::string place = "bone " + std::to_string(i);
    if (bone.xzx_min.hasNaN() || bone.xzx_max.hasNaN())
      throw ik_error(place, "a joint limit is NaN");
    if ((bone.xzx_min.array() > bone.xzx_max.array()).any())
      throw ik_error(place, "xzx_min exceeds xzx_max");
    if (!bone.xzx.allFinite()) throw ik_error(place, "start angles are not finite");
  }

  const Eigen::Index k = effectors.size();
  check_effector_indices(oriented, k, "oriented");
  if (orientations.size() != 4 * oriented.size())
    throw ik_error("orientations", std::to_string(orientations.size()) + " values for " +
                                       std::to_string(oriented.size()) +
                                       " oriented effectors (4 per effector expected)");
  for (Eigen::Index o = 0; o < oriented.size(); ++o) {
    const std::string place = "orientations[" + std::to_string(o) + "]";
    const Eigen::Vector4d q = orientations.segment<4>(4 * o);
    if (!q.allFinite()) throw ik_error(place, "a quaternion component is not finite");
    if (std::abs(q.norm() - 1.0) > 1e-4)
      throw ik_error(place, "not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
  }
  if (weights.size() != 0 && weights.size() != 2 * k)
    throw ik_error("weights", std::to_string(weights.size()) + " values for " + std::to_string(k) +
                                  " effectors (none, or 2 per effector expected)");
  for (Eigen::Index w = 0; w < weights.size(); ++w)
    if (!std::isfinite(weights(w)) || weights(w) < 0.0)
      throw ik_error("weights[" + std::to_string(w) + "]", "must be finite and non-negative");
  if (chain_lengths.size() != 0 && chain_lengths.size() != k)
    throw ik_error("chain_lengths", std::to_string(chain_lengths.size()) + " values for " +
                                        std::to_string(k) + " effectors (none, or 1 per effector expected)");
  for (Eigen::Index e = 0; e < chain_lengths.size(); ++e) {
    const int depth = depth_of(*skeleton, effectors(e));
    if (chain_lengths(e) < 0 || chain_lengths(e) > depth)
      throw ik_error("chain_lengths[" + std::to_string(e) + "]",
                     std::to_string(chain_lengths(e)) + " outside [0, " + std::to_string(depth) +
                         "] (0: every ancestor; bone " + std::to_string(effectors(e)) + " has " +
                         std::to_string(depth) + " bones up to its root)");
  }
  check_effector_indices(poled, k, "poled");
  if (poles.size() != 3 * poled.size())
    throw ik_error("poles", std::to_string(poles.size()) + " values for " +
                                std::to_string(poled.size()) + " poles (3 per pole expected)");
  if (!poles.allFinite()) throw ik_error("poles", "a pole coordinate is not finite");
  for (Eigen::Index p = 0; p < poled.size(); ++p) {
    const int e = poled(p);
    const int length = chain_lengths.size() ? chain_lengths(e) : 0;
    if (chain_of(*skeleton, effectors(e), length).size() < 2)
      throw ik_error("poled[" + std::to_string(p) + "]",
                     "the chain of bone " + std::to_string(effectors(e)) +
                         " has fewer than 2 bones: no middle joint to turn towards a pole");
  }
  if (solver != "lm" &&
      (oriented.size() || weights.size() || chain_lengths.size() || poled.size()))
    throw ik_error("solver", "\"" + solver +
                                 "\" solves tip positions only (SPEC §3): orientations, weights, "
                                 "chain lengths and poles need \"lm\"");
}

void IkJob::Run() {
  Validate();
  const Skeleton& bones = *skeleton;
  double size = 0.0;
  for (const Bone& bone : bones) size += bone.length;
  if (size == 0.0) size = 1.0;
  const double stop_objective = tolerance * size * size;
  const Eigen::Index k = effectors.size();

  IkGoals goals;
  goals.effectors = effectors;
  goals.positions = targets;
  goals.position_weights =
      weights.size() ? Eigen::VectorXd(weights(Eigen::seqN(0, k, 2))) : Eigen::VectorXd::Ones(k);
  goals.size = size;
  for (Eigen::Index o = 0; o < oriented.size(); ++o) {
    goals.oriented.push_back(oriented(o));
    const Eigen::Vector4d q = orientations.segment<4>(4 * o).normalized();
    goals.rotations.push_back(Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix());
  }
  goals.rotation_weights.resize(oriented.size());
  for (Eigen::Index o = 0; o < oriented.size(); ++o)
    goals.rotation_weights(o) = weights.size() ? weights(2 * oriented(o) + 1) : 1.0;
  if (chain_lengths.size()) {
    goals.held.assign(bones.size(), true);
    for (Eigen::Index e = 0; e < k; ++e)
      for (const int bone : chain_of(bones, effectors(e), chain_lengths(e))) goals.held[bone] = false;
  }
  for (Eigen::Index p = 0; p < poled.size(); ++p) {
    const int e = poled(p);
    const std::vector<int> chain =
        chain_of(bones, effectors(e), chain_lengths.size() ? chain_lengths(e) : 0);
    const int n = static_cast<int>(chain.size());
    goals.pole_root.push_back(chain.back());
    goals.pole_middle.push_back(chain[n - 1 - n / 2]);
    goals.pole_end.push_back(effectors(e));
    goals.poles.push_back(poles.segment<3>(3 * p));
  }

  Eigen::VectorXd a = skeleton_angles(bones);
  if (solver == "lm") {
    LevenbergMarquardtReport report;
    levenberg_marquardt(bones, goals, max_iterations, stop_objective, a, report);
    iterations = report.iterations;
    objective = report.objective;
    objective_history = std::move(report.objective_history);
  } else {
    std::function<double(const Eigen::VectorXd&)> f;
    std::function<Eigen::VectorXd(const Eigen::VectorXd&)> grad_f;
    std::function<void(Eigen::VectorXd&)> proj_z;
    end_effectors_objective_and_gradient(bones, effectors, targets, f, grad_f, proj_z,
                                         solver == "pgd-analytic");
    iterations = projected_gradient_descent(f, grad_f, proj_z, max_iterations, stop_objective, a,
                                            objective_history);
    objective = objective_history.back();
  }
  converged = objective <= stop_objective;

  // Per-effector errors at the solution.
  KinematicsWorkspace work(bones);
  pose_joint_frames(bones, a, work);
  position_errors.resize(k);
  for (Eigen::Index e = 0; e < k; ++e)
    position_errors(e) = (work.tip[effectors(e)] - targets.segment<3>(3 * e)).norm();
  orientation_errors_deg.setConstant(k, std::numeric_limits<double>::quiet_NaN());
  for (size_t o = 0; o < goals.oriented.size(); ++o) {
    const int e = goals.oriented[o];
    const Eigen::AngleAxisd turn(work.frame[effectors(e)] * goals.rotations[o].transpose());
    orientation_errors_deg(e) = turn.angle() * 180.0 / M_PI;
  }
  angles = std::move(a);
}

}  // namespace kinema

#include "kinema/runtime/ik_job.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/end_effectors_objective_and_gradient.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/levenberg_marquardt.h"
#include "kinema/runtime/parents_first_order.h"
#include "kinema/runtime/projected_gradient_descent.h"

namespace kinema {

const std::vector<std::string> kIkSolverNames = {"lm", "pgd", "pgd-analytic"};

namespace {

Error ik_error(const std::string& place, const std::string& problem) {
  return Error("ik", place, problem);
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
}

void IkJob::Run() {
  Validate();
  const Skeleton& bones = *skeleton;
  double size = 0.0;
  for (const Bone& bone : bones) size += bone.length;
  if (size == 0.0) size = 1.0;
  const double stop_objective = tolerance * size * size;

  Eigen::VectorXd a = skeleton_angles(bones);
  if (solver == "lm") {
    LevenbergMarquardtReport report;
    levenberg_marquardt(bones, effectors, targets, max_iterations, stop_objective, a, report);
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
  angles = std::move(a);
  converged = objective <= stop_objective;
}

}  // namespace kinema

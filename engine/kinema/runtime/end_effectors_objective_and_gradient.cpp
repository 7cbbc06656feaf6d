#include "kinema/runtime/end_effectors_objective_and_gradient.h"

#include <memory>

#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/kinematics_jacobian.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema {

void end_effectors_objective_and_gradient(
    const Skeleton& skeleton, const Eigen::VectorXi& b, const Eigen::VectorXd& xb0,
    std::function<double(const Eigen::VectorXd&)>& f,
    std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
    std::function<void(Eigen::VectorXd&)>& proj_z, const bool analytic) {
  f = [&skeleton, b, xb0](const Eigen::VectorXd& A) {
    return (transformed_tips(copy_skeleton_at(skeleton, A), b) - xb0).squaredNorm();
  };
  if (analytic) {
    // std::function must be copyable, so the workspace is shared.
    auto work = std::make_shared<KinematicsWorkspace>(skeleton);
    grad_f = [&skeleton, b, xb0, work](const Eigen::VectorXd& A) -> Eigen::VectorXd {
      Eigen::VectorXd x;
      Eigen::MatrixXd J;
      tips_and_jacobian(skeleton, A, b, *work, x, &J);
      return 2.0 * J.transpose() * (x - xb0);
    };
  } else {
    grad_f = [&skeleton, b, xb0](const Eigen::VectorXd& A) -> Eigen::VectorXd {
      const Skeleton posed = copy_skeleton_at(skeleton, A);
      Eigen::MatrixXd J;
      kinematics_jacobian(posed, b, J);
      return 2.0 * J.transpose() * (transformed_tips(posed, b) - xb0);
    };
  }
  proj_z = [&skeleton](Eigen::VectorXd& A) {
    for (size_t i = 0; i < skeleton.size(); ++i)
      A.segment<3>(3 * i) =
          A.segment<3>(3 * i).cwiseMax(skeleton[i].xzx_min).cwiseMin(skeleton[i].xzx_max);
  };
}

}  // namespace kinema

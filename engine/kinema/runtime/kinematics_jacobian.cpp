#include "kinema/runtime/kinematics_jacobian.h"

#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/transformed_tips.h"

namespace kinema {

void kinematics_jacobian(const Skeleton& skeleton, const Eigen::VectorXi& b, Eigen::MatrixXd& J) {
  const double h = 1e-7;
  const Eigen::VectorXd A = skeleton_angles(skeleton);
  const Eigen::VectorXd x0 = transformed_tips(skeleton, b);
  J.resize(3 * b.size(), A.size());
  for (Eigen::Index j = 0; j < A.size(); ++j) {
    Eigen::VectorXd perturbed = A;
    perturbed(j) += h;
    J.col(j) = (transformed_tips(copy_skeleton_at(skeleton, perturbed), b) - x0) / h;
  }
}

}  // namespace kinema

#include "kinema/runtime/linear_blend_skinning.h"

namespace kinema {

void linear_blend_skinning(const Eigen::MatrixXd& V, const Skeleton& skeleton, const Transforms& T,
                           const Eigen::MatrixXd& W, Eigen::MatrixXd& U) {
  U = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index j = 0; j < V.rows(); ++j) {
    const Eigen::Vector3d rest = V.row(j).transpose();
    for (size_t i = 0; i < skeleton.size(); ++i) {
      const int column = skeleton[i].weight_index;
      if (column < 0) continue;
      U.row(j) += W(j, column) * (T[i] * rest).transpose();
    }
  }
}

}  // namespace kinema

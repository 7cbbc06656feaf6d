#include "kinema/runtime/bounding_box_diagonal.h"

namespace kinema {

double bounding_box_diagonal(const Eigen::MatrixXd& V) {
  return V.rows() ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm() : 0.0;
}

}  // namespace kinema

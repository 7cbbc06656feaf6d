#include "kinema/runtime/per_vertex_normals.h"

#include <Eigen/Geometry>

namespace kinema {

void per_vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXd& N) {
  N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d twice_area_normal = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += twice_area_normal.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double length = N.row(v).norm();
    if (length > 0.0)
      N.row(v) /= length;
    else
      N.row(v) << 0.0, 0.0, 1.0;
  }
}

}  // namespace kinema

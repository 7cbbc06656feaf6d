#include "kinema/runtime/line_search.h"

namespace kinema {

double line_search(const std::function<double(const Eigen::VectorXd&)>& f,
                   const std::function<void(Eigen::VectorXd&)>& proj_z, const Eigen::VectorXd& z,
                   const Eigen::VectorXd& dz, const double max_step) {
  const double threshold = 1e-4;
  const double f0 = f(z);
  Eigen::VectorXd z_ls(z.size());
  for (double alpha = max_step; alpha > threshold; alpha *= 0.5) {
    z_ls = z - alpha * dz;
    proj_z(z_ls);
    if (f(z_ls) < f0) return alpha;
  }
  return 0.0;
}

}  // namespace kinema

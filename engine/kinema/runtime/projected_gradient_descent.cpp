#include "kinema/runtime/projected_gradient_descent.h"

#include <limits>

#include "kinema/runtime/line_search.h"

namespace kinema {

int projected_gradient_descent(const std::function<double(const Eigen::VectorXd&)>& f,
                               const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
                               const std::function<void(Eigen::VectorXd&)>& proj_z,
                               const int max_iters, const double stop_objective,
                               Eigen::VectorXd& z, std::vector<double>& history) {
  const double max_step = 10000.0;
  proj_z(z);
  history.assign(1, f(z));
  int iterations = 0;
  while (iterations < max_iters && history.back() > stop_objective) {
    const Eigen::VectorXd dz = grad_f(z);
    const double alpha = line_search(f, proj_z, z, dz, max_step);
    if (alpha == 0.0) break;
    z -= alpha * dz;
    proj_z(z);
    ++iterations;
    history.push_back(f(z));
  }
  return iterations;
}

void projected_gradient_descent(const std::function<double(const Eigen::VectorXd&)>& f,
                                const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
                                const std::function<void(Eigen::VectorXd&)>& proj_z,
                                const int max_iters, Eigen::VectorXd& z) {
  std::vector<double> history;
  projected_gradient_descent(f, grad_f, proj_z, max_iters,
                             -std::numeric_limits<double>::infinity(), z, history);
}

}  // namespace kinema

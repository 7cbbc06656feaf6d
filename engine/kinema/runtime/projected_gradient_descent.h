#pragma once
// Projected gradient descent of the seed (SPEC §3): each iteration takes
// dz = ∇f(z), α = line_search(f, proj_z, z, dz, 10000) (the max_step course implementations use),
// z ← proj(z − α·dz).
//
// Inputs:
//   f, grad_f  objective #z → scalar and its gradient #z → #z
//   proj_z     projection onto the admissible set, in place
//   max_iters  iterations to run at most
//   z          #z start point (admissible or not: it is projected first)
// Outputs:
//   z          #z final point, admissible; f never rises from one iteration to
//              the next (the line search returns 0 rather than a rising step)
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace kinema {

void projected_gradient_descent(const std::function<double(const Eigen::VectorXd&)>& f,
                                const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
                                const std::function<void(Eigen::VectorXd&)>& proj_z,
                                const int max_iters, Eigen::VectorXd& z);

// The same, also stopping once f(z) ≤ stop_objective or when the line search
// finds no decreasing step (z would not change again).
//
// Outputs, besides z:
//   history  1 + #iterations objective values: at the start, then after each iteration
//   returns  iterations taken
int projected_gradient_descent(const std::function<double(const Eigen::VectorXd&)>& f,
                               const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad_f,
                               const std::function<void(Eigen::VectorXd&)>& proj_z,
                               const int max_iters, const double stop_objective,
                               Eigen::VectorXd& z, std::vector<double>& history);

}  // namespace kinema

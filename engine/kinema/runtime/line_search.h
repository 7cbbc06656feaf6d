#pragma once
// Backtracking line search of the seed (SPEC §3): start at max_step and halve
// until the projected step lowers the objective, E(proj(z − α·dz)) < E(z).
//
// Inputs:
//   f         objective, #z → scalar
//   proj_z    projection onto the admissible set, in place
//   z         #z current point
//   dz        #z descent direction (the gradient: the step is −α·dz)
//   max_step  first α tried
// Outputs:
//   returns   the first α of max_step, max_step/2, ... above the threshold 1e-4
//             that lowers E; 0 when none does. (The seed returned the last,
//             untested, halved α there, which can raise E; 0 makes the step a
//             no-op, so a caller never takes an increasing step.)
#include <Eigen/Core>
#include <functional>

namespace kinema {

double line_search(const std::function<double(const Eigen::VectorXd&)>& f,
                   const std::function<void(Eigen::VectorXd&)>& proj_z, const Eigen::VectorXd& z,
                   const Eigen::VectorXd& dz, const double max_step);

}  // namespace kinema

#include "kinema/runtime/levenberg_marquardt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "kinema/runtime/analytic_kinematics_jacobian.h"

namespace kinema {

void levenberg_marquardt(const Skeleton& skeleton, const Eigen::VectorXi& b,
                         const Eigen::VectorXd& q, const int max_iters,
                         const double stop_objective, Eigen::VectorXd& a,
                         LevenbergMarquardtReport& report) {
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(skeleton.size());
  const Eigen::Index rows = q.size();
  Eigen::VectorXd lo(n), hi(n);
  for (size_t i = 0; i < skeleton.size(); ++i) {
    lo.segment<3>(3 * i) = skeleton[i].xzx_min;
    hi.segment<3>(3 * i) = skeleton[i].xzx_max;
  }
  a = a.cwiseMax(lo).cwiseMin(hi);

  // Everything the loop touches is sized here, once.
  KinematicsWorkspace work(skeleton);
  Eigen::VectorXd x(rows), x_trial(rows), r(rows), g(n), delta(n), trial(n), step(n), Jstep(rows);
  Eigen::MatrixXd J(rows, n), J_trial(rows, n), J_free(rows, n);
  Eigen::MatrixXd small_system(rows, rows);
  Eigen::LDLT<Eigen::MatrixXd> small_solver(rows);
  Eigen::MatrixXd large_system;
  Eigen::LDLT<Eigen::MatrixXd> large_solver;
  Eigen::VectorXd y(rows), rhs;
  std::vector<Eigen::Index> free;
  free.reserve(n);

  tips_and_jacobian(skeleton, a, b, work, x, &J);
  r = x - q;
  double E = r.squaredNorm();
  report.objective_history.assign(1, E);
  report.iterations = 0;

  double lambda = -1.0;  // set from the first system's diagonal
  double nu = 2.0;
  while (report.iterations < max_iters && E > stop_objective) {
    g.noalias() = J.transpose() * r;
    free.clear();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (lo(i) == hi(i)) continue;
      if (a(i) <= lo(i) && g(i) > 0.0) continue;  // −g points below the lower limit
      if (a(i) >= hi(i) && g(i) < 0.0) continue;  // −g points above the upper limit
      free.push_back(i);
    }
    const Eigen::Index nf = static_cast<Eigen::Index>(free.size());
    double g_free = 0.0;
    for (const Eigen::Index i : free) g_free = std::max(g_free, std::abs(g(i)));
    if (nf == 0 || g_free == 0.0) break;
    for (Eigen::Index c = 0; c < nf; ++c) J_free.col(c) = J.col(free[c]);
    const auto Jf = J_free.leftCols(nf);

    const bool dual = nf > rows;
    if (dual) {
      small_system.noalias() = Jf * Jf.transpose();
    } else {
      if (large_system.rows() != nf) {
        large_system.resize(nf, nf);
        rhs.resize(nf);
      }
      large_system.noalias() = Jf.transpose() * Jf;
    }
    const double diagonal_max =
        std::max((dual ? small_system : large_system).diagonal().maxCoeff(), 1e-300);
    // Nielsen's start: τ · max diag with τ = 1e-3.
    if (lambda < 0.0) lambda = 1e-3 * diagonal_max;

    if (dual) {
      small_system.diagonal().array() += lambda;
      small_solver.compute(small_system);
      y = small_solver.solve(r);
      delta.head(nf).noalias() = -Jf.transpose() * y;
    } else {
      large_system.diagonal().array() += lambda;
      large_solver.compute(large_system);
      rhs.noalias() = -Jf.transpose() * r;
      delta.head(nf) = large_solver.solve(rhs);
    }

    trial = a;
    for (Eigen::Index c = 0; c < nf; ++c) trial(free[c]) += delta(c);
    trial = trial.cwiseMax(lo).cwiseMin(hi);
    step = trial - a;
    ++report.iterations;
    if (step.norm() <= 1e-12 * (a.norm() + 1e-12)) {
      report.objective_history.push_back(E);
      break;
    }

    tips_and_jacobian(skeleton, trial, b, work, x_trial, &J_trial);
    const double E_trial = (x_trial - q).squaredNorm();
    Jstep.noalias() = J * step;
    const double predicted = E - (r + Jstep).squaredNorm();
    if (E_trial < E) {
      const double rho = predicted > 0.0 ? (E - E_trial) / predicted : 1.0;
      a = trial;
      x.swap(x_trial);
      J.swap(J_trial);
      r = x - q;
      E = E_trial;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
    } else {
      lambda *= nu;
      nu *= 2.0;
    }
    report.objective_history.push_back(E);
    // Past this the step is below any angle's resolution: nothing decreases E.
    if (lambda > 1e16 * diagonal_max) break;
  }
  report.objective = E;
  report.converged = E <= stop_objective;
}

}  // namespace kinema

#include "kinema/runtime/levenberg_marquardt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "kinema/runtime/analytic_kinematics_jacobian.h"

namespace kinema {

namespace {

// One damped Gauss–Newton descent from a start, with every buffer sized once
// and reused by each restart.
class Descent {
 public:
  Descent(const Skeleton& skeleton, const Eigen::VectorXi& b, const Eigen::VectorXd& q,
          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi)
      : skeleton_(skeleton), b_(b), q_(q), lo_(lo), hi_(hi), n_(lo.size()), rows_(q.size()),
        work_(skeleton), x_(rows_), x_trial_(rows_), r_(rows_), g_(n_), delta_(n_),
        trial_(n_), step_(n_), Jstep_(rows_), y_(rows_), J_(rows_, n_), J_trial_(rows_, n_),
        small_system_(rows_, rows_), small_solver_(rows_) {
    free_.reserve(n_);
  }

  double objective(const Eigen::VectorXd& a) {
    tips_and_jacobian(skeleton_, a, b_, work_, x_trial_, nullptr);
    return (x_trial_ - q_).squaredNorm();
  }

  // Descends from a (admissible) for at most `budget` iterations. After each
  // iteration, appends the best E seen by any descent so far (best_E, kept with
  // its angles best_a) to history; returns the iterations taken. With
  // stop_on_stall, also ends after 4 accepted steps in a row that each fail to
  // cut E by 10%: Gauss–Newton converges fast to a goal it can reach, so slow
  // progress means a minimum above zero, where a restart does better.
  int run(Eigen::VectorXd a, const int budget, const double stop_objective, const bool stop_on_stall,
          double& best_E, Eigen::VectorXd& best_a, std::vector<double>& history) {
    tips_and_jacobian(skeleton_, a, b_, work_, x_, &J_);
    r_ = x_ - q_;
    double E = r_.squaredNorm();
    auto keep_best = [&]() {
      if (E < best_E) {
        best_E = E;
        best_a = a;
      }
    };
    keep_best();
    int iterations = 0;
    double lambda = -1.0;  // set from the first system's diagonal
    double nu = 2.0;
    int slow = 0;
    while (iterations < budget && E > stop_objective) {
      g_.noalias() = J_.transpose() * r_;
      free_.clear();
      for (Eigen::Index i = 0; i < n_; ++i) {
        if (lo_(i) == hi_(i)) continue;
        if (a(i) <= lo_(i) && g_(i) > 0.0) continue;  // −g points below the lower limit
        if (a(i) >= hi_(i) && g_(i) < 0.0) continue;  // −g points above the upper limit
        free_.push_back(i);
      }
      const Eigen::Index nf = static_cast<Eigen::Index>(free_.size());
      double g_free = 0.0;
      for (const Eigen::Index i : free_) g_free = std::max(g_free, std::abs(g_(i)));
      if (nf == 0 || g_free == 0.0) {  // stationary: no admissible descent
        ++iterations;
        history.push_back(best_E);
        break;
      }
      // The free columns, gathered only when some angle is held.
      if (nf < n_) {
        if (J_free_.size() == 0) J_free_.resize(rows_, n_);
        for (Eigen::Index c = 0; c < nf; ++c) J_free_.col(c) = J_.col(free_[c]);
      }
      const Eigen::Ref<const Eigen::MatrixXd> Jf =
          nf < n_ ? Eigen::Ref<const Eigen::MatrixXd>(J_free_.leftCols(nf))
                  : Eigen::Ref<const Eigen::MatrixXd>(J_);

      // Fewer residuals than free angles: solve the 3k × 3k form.
      const bool dual = nf > rows_;
      if (dual) {
        small_system_.noalias() = Jf * Jf.transpose();
      } else {
        if (large_system_.rows() != nf) {
          large_system_.resize(nf, nf);
          rhs_.resize(nf);
        }
        large_system_.noalias() = Jf.transpose() * Jf;
      }
      const double diagonal_max =
          std::max((dual ? small_system_ : large_system_).diagonal().maxCoeff(), 1e-300);
      if (lambda < 0.0) lambda = 1e-3 * diagonal_max;  // Nielsen's start, τ = 1e-3

      if (dual) {
        small_system_.diagonal().array() += lambda;
        small_solver_.compute(small_system_);
        y_ = small_solver_.solve(r_);
        delta_.head(nf).noalias() = -Jf.transpose() * y_;
      } else {
        large_system_.diagonal().array() += lambda;
        large_solver_.compute(large_system_);
        rhs_.noalias() = -Jf.transpose() * r_;
        delta_.head(nf) = large_solver_.solve(rhs_);
      }

      trial_ = a;
      for (Eigen::Index c = 0; c < nf; ++c) trial_(free_[c]) += delta_(c);
      trial_ = trial_.cwiseMax(lo_).cwiseMin(hi_);
      step_ = trial_ - a;
      ++iterations;
      if (step_.norm() <= 1e-12 * (a.norm() + 1e-12)) {
        history.push_back(best_E);
        break;
      }

      tips_and_jacobian(skeleton_, trial_, b_, work_, x_trial_, &J_trial_);
      const double E_trial = (x_trial_ - q_).squaredNorm();
      Jstep_.noalias() = J_ * step_;
      const double predicted = E - (r_ + Jstep_).squaredNorm();
      if (E_trial < E) {
        slow = E_trial > 0.9 * E ? slow + 1 : 0;
        const double rho = predicted > 0.0 ? (E - E_trial) / predicted : 1.0;
        a = trial_;
        x_.swap(x_trial_);
        J_.swap(J_trial_);
        r_ = x_ - q_;
        E = E_trial;
        keep_best();
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
      } else {
        lambda *= nu;
        nu *= 2.0;
      }
      history.push_back(best_E);
      // Past this the step is below any angle's resolution: nothing lowers E.
      if (lambda > 1e16 * diagonal_max) break;
      if (stop_on_stall && slow >= 4) break;
    }
    return iterations;
  }

 private:
  const Skeleton& skeleton_;
  const Eigen::VectorXi& b_;
  const Eigen::VectorXd& q_;
  const Eigen::VectorXd& lo_;
  const Eigen::VectorXd& hi_;
  const Eigen::Index n_, rows_;
  KinematicsWorkspace work_;
  Eigen::VectorXd x_, x_trial_, r_, g_, delta_, trial_, step_, Jstep_, y_, rhs_;
  Eigen::MatrixXd J_, J_trial_, J_free_, small_system_, large_system_;
  Eigen::LDLT<Eigen::MatrixXd> small_solver_, large_solver_;
  std::vector<Eigen::Index> free_;
};

}  // namespace

void levenberg_marquardt(const Skeleton& skeleton, const Eigen::VectorXi& b,
                         const Eigen::VectorXd& q, const int max_iters,
                         const double stop_objective, Eigen::VectorXd& a,
                         LevenbergMarquardtReport& report) {
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(skeleton.size());
  Eigen::VectorXd lo(n), hi(n);
  for (size_t i = 0; i < skeleton.size(); ++i) {
    lo.segment<3>(3 * i) = skeleton[i].xzx_min;
    hi.segment<3>(3 * i) = skeleton[i].xzx_max;
  }
  a = a.cwiseMax(lo).cwiseMin(hi);

  Descent descent(skeleton, b, q, lo, hi);
  double best_E = descent.objective(a);
  Eigen::VectorXd best_a = a;
  report.objective_history.assign(1, best_E);
  report.iterations = 0;
  report.starts = 0;
  // Fixed seed: the same problem always gets the same restarts.
  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Restarts take up to 3/4 of the budget; the rest polishes the best pose
  // without the stall test, for goals that are out of reach, where the best is
  // a minimum above zero.
  Eigen::VectorXd start = a;
  const int restart_budget = max_iters - max_iters / 4;
  while (report.iterations < restart_budget && best_E > stop_objective) {
    ++report.starts;
    report.iterations += descent.run(start, restart_budget - report.iterations, stop_objective,
                                     true, best_E, best_a, report.objective_history);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double low = std::max(lo(i), -180.0), high = std::min(hi(i), 180.0);
      // A range entirely beyond ±180° gets its point nearest 0.
      start(i) = low <= high ? low + (high - low) * unit(rng) : std::clamp(0.0, lo(i), hi(i));
    }
  }
  if (report.iterations < max_iters && best_E > stop_objective) {
    ++report.starts;
    start = best_a;
    report.iterations += descent.run(start, max_iters - report.iterations, stop_objective, false,
                                     best_E, best_a, report.objective_history);
  }
  a = best_a;
  report.objective = best_E;
  report.converged = best_E <= stop_objective;
}

}  // namespace kinema

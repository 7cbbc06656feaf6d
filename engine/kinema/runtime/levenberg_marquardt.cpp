#include "kinema/runtime/levenberg_marquardt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kinema/runtime/align_shared_bones.h"
#include "kinema/runtime/ik_residual.h"

namespace kinema {

namespace {

constexpr int kOrientedDraws = 2;
// Solves per iteration at most: each pins the angles its step would carry
// past a limit, the last clamps (levenberg_marquardt.h: 99% reached with 4 on
// the figure's whole body, 100% with 8 at no fewer iterations).
constexpr int kPinPasses = 4;
// An effector counts as missed, for a restart of its limb alone, when its
// share of E is at least this fraction of the worst effector's.
constexpr double kMissedShare = 0.1;

// One damped Gauss–Newton descent from a start, with every buffer sized once
// and reused by each restart.
class Descent {
 public:
  Descent(IkResidual& residual, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi)
      : residual_(residual), lo_(lo), hi_(hi), n_(lo.size()), rows_(residual.rows()), r_(rows_),
        r_trial_(rows_), g_(n_), delta_(n_), trial_(n_), step_(n_), Jstep_(rows_), y_(rows_),
        J_(rows_, n_), J_trial_(rows_, n_), small_system_(rows_, rows_) {
    free_.reserve(n_);
  }

  // The residual at a, for the per-effector errors.
  const Eigen::VectorXd& residual_at(const Eigen::VectorXd& a) {
    residual_.evaluate(a, r_trial_, nullptr);
    return r_trial_;
  }

  double objective(const Eigen::VectorXd& a) { return residual_at(a).squaredNorm(); }

  int run(Eigen::VectorXd a, const int budget, const double stop_objective, const bool stop_on_stall,
          double& best_E, Eigen::VectorXd& best_a, std::vector<double>& history) {
    residual_.evaluate(a, r_, &J_);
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
      // Each pass solves the damped system on the free angles for the
      // residual left by the angles already pinned; an angle the step would
      // carry past a limit is pinned there and the others solve again, so
      // that they make up for it instead of the step being clamped out of
      // shape. The last pass clamps whatever still overshoots.
      trial_ = a;
      shifted_r_ = r_;
      double diagonal_max = 0.0;
      bool dual_pinned = false;  // the dual matrix holds the last pass's, to be downdated
      for (int pass = 0;; ++pass) {
        const Eigen::Index free_count = static_cast<Eigen::Index>(free_.size());
        if (free_count == 0) break;
        // Fewer residuals than free angles: solve the 3k × 3k form. Its
        // matrix after a pin is the one before less the pinned columns' outer
        // products (the damping on its diagonal stays, and the lower half is
        // all that is read), so that only the first pass gathers the free
        // columns and multiplies out J_F J_Fᵀ.
        const bool dual = free_count > rows_;
        if (dual && dual_pinned) {
          for (const Eigen::Index i : pinned_)
            small_system_.selfadjointView<Eigen::Lower>().rankUpdate(J_.col(i), -1.0);
          solve_damped(small_system_, shifted_r_, y_);
          for (Eigen::Index c = 0; c < free_count; ++c) delta_(c) = -J_.col(free_[c]).dot(y_);
        } else {
          // The free columns, gathered only when some angle is held.
          if (free_count < n_) {
            if (J_free_.size() == 0) J_free_.resize(rows_, n_);
            for (Eigen::Index c = 0; c < free_count; ++c) J_free_.col(c) = J_.col(free_[c]);
          }
          const Eigen::Ref<const Eigen::MatrixXd> Jf =
              free_count < n_ ? Eigen::Ref<const Eigen::MatrixXd>(J_free_.leftCols(free_count))
                              : Eigen::Ref<const Eigen::MatrixXd>(J_);
          Eigen::MatrixXd& system = dual ? small_system_ : large_system_;
          if (dual) {
            small_system_.noalias() = Jf * Jf.transpose();
          } else {
            if (large_system_.rows() != free_count) {
              large_system_.resize(free_count, free_count);
              rhs_.resize(free_count);
            }
            large_system_.noalias() = Jf.transpose() * Jf;
          }
          if (pass == 0) {
            diagonal_max = std::max(system.diagonal().maxCoeff(), 1e-300);
            if (lambda < 0.0) lambda = 1e-3 * diagonal_max;  // Nielsen's start, τ = 1e-3
          }
          system.diagonal().array() += lambda;
          if (dual) {
            solve_damped(small_system_, shifted_r_, y_);
            delta_.head(free_count).noalias() = -Jf.transpose() * y_;
          } else {
            rhs_.noalias() = -Jf.transpose() * shifted_r_;
            solve_damped(large_system_, rhs_, x_);
            delta_.head(free_count) = x_;
          }
        }

        bool pinned = false;
        pinned_.clear();
        if (pass + 1 < kPinPasses) {
          size_t kept = 0;
          for (Eigen::Index c = 0; c < free_count; ++c) {
            const Eigen::Index i = free_[c];
            const double to = a(i) + delta_(c);
            if (to < lo_(i) || to > hi_(i)) {
              trial_(i) = to < lo_(i) ? lo_(i) : hi_(i);
              shifted_r_.noalias() += J_.col(i) * (trial_(i) - a(i));
              pinned_.push_back(i);
              pinned = true;
            } else {
              free_[kept++] = i;
            }
          }
          if (pinned) {
            free_.resize(kept);
            dual_pinned = dual && static_cast<Eigen::Index>(kept) > rows_;
            continue;
          }
        }
        for (Eigen::Index c = 0; c < free_count; ++c) trial_(free_[c]) = a(free_[c]) + delta_(c);
        break;
      }
      trial_ = trial_.cwiseMax(lo_).cwiseMin(hi_);
      step_ = trial_ - a;
      ++iterations;
      if (step_.norm() <= 1e-12 * (a.norm() + 1e-12)) {
        history.push_back(best_E);
        break;
      }

      residual_.evaluate(trial_, r_trial_, &J_trial_);
      const double E_trial = r_trial_.squaredNorm();
      Jstep_.noalias() = J_ * step_;
      const double predicted = E - (r_ + Jstep_).squaredNorm();
      if (E_trial < E) {
        slow = E_trial > 0.9 * E ? slow + 1 : 0;
        const double rho = predicted > 0.0 ? (E - E_trial) / predicted : 1.0;
        a = trial_;
        r_.swap(r_trial_);
        J_.swap(J_trial_);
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
  // x = S⁻¹ b for the damped system S (lower half read): Cholesky, which is
  // 10% of a full-body solve faster than pivoted LDLᵀ and gives the same
  // steps, or LDLᵀ where rounding leaves S not positive definite (J Jᵀ is
  // singular on rigs whose goals over-determine a limb, and λ can be small).
  void solve_damped(const Eigen::MatrixXd& S, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    cholesky_.compute(S);
    if (cholesky_.info() == Eigen::Success) {
      x = cholesky_.solve(b);
      return;
    }
    pivoted_.compute(S);
    x = pivoted_.solve(b);
  }

  IkResidual& residual_;
  const Eigen::VectorXd& lo_;
  const Eigen::VectorXd& hi_;
  const Eigen::Index n_, rows_;
  Eigen::VectorXd r_, shifted_r_, r_trial_, g_, delta_, trial_, step_, Jstep_, y_, rhs_, x_;
  Eigen::MatrixXd J_, J_trial_, J_free_, small_system_, large_system_;
  Eigen::LLT<Eigen::MatrixXd> cholesky_;
  Eigen::LDLT<Eigen::MatrixXd> pivoted_;
  std::vector<Eigen::Index> free_, pinned_;
};

// Which effectors each bone moves, to restart only the limbs that missed.
class EffectorSets {
 public:
  EffectorSets(const Skeleton& skeleton, const IkGoals& goals)
      : goals_(goals), moves_(skeleton.size(), std::vector<bool>(goals.effectors.size(), false)) {
    for (Eigen::Index e = 0; e < goals.effectors.size(); ++e)
      for (int j = goals.effectors(e); j >= 0; j = skeleton[j].parent) moves_[j][e] = true;
  }

  bool several() const { return goals_.effectors.size() > 1; }

  // Marks for redrawing the bones that move only effectors that missed their
  // goals at residual r; false (nothing marked) when every effector missed,
  // or none did, or no bone moves only missed ones.
  bool redraw_unmet(const Eigen::VectorXd& r, const double stop_objective, std::vector<bool>& redraw) const {
    const Eigen::Index k = goals_.effectors.size();
    Eigen::VectorXd error(k);
    for (Eigen::Index e = 0; e < k; ++e) error(e) = r.segment<3>(3 * e).squaredNorm();
    for (size_t o = 0; o < goals_.oriented.size(); ++o)
      error(goals_.oriented[o]) += r.segment<3>(3 * k + 3 * static_cast<Eigen::Index>(o)).squaredNorm();
    std::vector<bool> unmet(k);
    int missed = 0;
    for (Eigen::Index e = 0; e < k; ++e) {
      unmet[e] = error(e) > stop_objective / k && error(e) >= kMissedShare * error.maxCoeff();
      missed += unmet[e];
    }
    if (missed == 0 || missed == k) return false;
    bool any = false;
    for (size_t j = 0; j < moves_.size(); ++j) {
      bool only_unmet = false;
      for (Eigen::Index e = 0; e < k; ++e) {
        if (!moves_[j][e]) continue;
        if (!unmet[e]) {
          only_unmet = false;
          break;
        }
        only_unmet = true;
      }
      redraw[j] = only_unmet;
      any = any || only_unmet;
    }
    return any;
  }

 private:
  const IkGoals& goals_;
  std::vector<std::vector<bool>> moves_;  // #bones × #k: bone j is in effector e's chain
};

}  // namespace

void levenberg_marquardt(const Skeleton& skeleton, const IkGoals& goals, const int max_iters,
                         const double stop_objective, Eigen::VectorXd& a,
                         LevenbergMarquardtReport& report) {
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(skeleton.size());
  Eigen::VectorXd lo(n), hi(n);
  for (size_t i = 0; i < skeleton.size(); ++i) {
    lo.segment<3>(3 * i) = skeleton[i].xzx_min;
    hi.segment<3>(3 * i) = skeleton[i].xzx_max;
  }
  a = a.cwiseMax(lo).cwiseMin(hi);
  // A held bone is one whose limits close on its start angles: no descent
  // frees it and every restart draws it there.
  for (size_t i = 0; i < goals.held.size(); ++i)
    if (goals.held[i]) lo.segment<3>(3 * i) = hi.segment<3>(3 * i) = a.segment<3>(3 * i);

  IkResidual residual(skeleton, goals, false);
  Descent descent(residual, lo, hi);
  double best_E = descent.objective(a);
  Eigen::VectorXd best_a = a;
  report.objective_history.assign(1, best_E);
  report.iterations = 0;
  report.starts = 0;
  // Fixed seed: the same problem always gets the same restarts.
  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // With several effectors the first descent starts from the shared bones
  // turned towards the goals (align_shared_bones.h) when that lowers E, so
  // that a pose near its goals, as while dragging, keeps its own start. The
  // residual was last evaluated at a, for best_E.
  Eigen::VectorXd start = align_shared_bones(skeleton, goals, lo, hi, a, residual.workspace());
  if (start != a && descent.objective(start) >= best_E) start = a;
  Eigen::VectorXd candidate(n);
  // Restarts take up to 3/4 of the budget; the rest polishes the best pose
  // without the stall test, for goals that are out of reach, where the best is
  // a minimum above zero.
  // Orientation goals over-determine chains with few joints (6 rows on the
  // robot arm's 5 angles), where stalls under the limits are common: each
  // restart starts from the lower-E of kOrientedDraws = 2 draws, which costs a
  // residual evaluation, not an iteration (robot arm, 6-DoF, 3 × 1000 goals:
  // 98.8–99.2% reached with one draw, 99.6–100% with two; more draws crowd the
  // starts into the basins of low local minima: 97–98% on the lamp with 4 or
  // 8). Position goals keep one draw, and with it the results they always had.
  const int draws = goals.oriented.empty() ? 1 : kOrientedDraws;
  const int restart_budget = max_iters - max_iters / 4;
  const EffectorSets sets(skeleton, goals);
  std::vector<bool> redraw(skeleton.size(), true);
  bool partial = false;
  while (report.iterations < restart_budget && best_E > stop_objective) {
    ++report.starts;
    report.iterations += descent.run(start, restart_budget - report.iterations, stop_objective,
                                     true, best_E, best_a, report.objective_history);
    // With several effectors, every other restart redraws only the limbs
    // that missed, keeping the pose of those that reached their goals.
    partial = !partial && sets.several() &&
              sets.redraw_unmet(descent.residual_at(best_a), stop_objective, redraw);
    if (!partial) redraw.assign(skeleton.size(), true);
    double start_E = std::numeric_limits<double>::infinity();
    for (int draw = 0; draw < draws; ++draw) {
      for (Eigen::Index i = 0; i < n; ++i) {
        const double low = std::max(lo(i), -180.0), high = std::min(hi(i), 180.0);
        // A range entirely beyond ±180° gets its point nearest 0.
        const double drawn = low <= high ? low + (high - low) * unit(rng) : std::clamp(0.0, lo(i), hi(i));
        candidate(i) = redraw[i / 3] ? drawn : best_a(i);
      }
      const double E = draws == 1 ? 0.0 : descent.objective(candidate);
      if (E < start_E) {
        start_E = E;
        start = candidate;
      }
    }
  }
  if (report.iterations < max_iters && best_E > stop_objective) {
    ++report.starts;
    start = best_a;
    report.iterations += descent.run(start, max_iters - report.iterations, stop_objective, false,
                                     best_E, best_a, report.objective_history);
  }

  // Poles: half of what is left descends on the primary rows plus the pole
  // rows at a small weight, from the best pose; the rest polishes that pose on
  // the primary rows alone. The result replaces the best pose only when its E
  // is no higher than the best's (or within stop_objective), so a pole never
  // costs the primary goals accuracy.
  const int left = max_iters - report.iterations;
  if (!goals.poles.empty() && left >= 2) {
    IkResidual with_poles(skeleton, goals, true);
    Descent secondary(with_poles, lo, hi);
    Eigen::VectorXd candidate = best_a;
    double candidate_E = secondary.objective(candidate);
    std::vector<double> unused;
    int used = secondary.run(best_a, left / 2, stop_objective, false, candidate_E, candidate, unused);
    Eigen::VectorXd polished = candidate;
    double polished_E = descent.objective(polished);
    used += descent.run(candidate, left - used, stop_objective, false, polished_E, polished, unused);
    if (polished_E <= std::max(best_E, stop_objective)) {
      best_E = polished_E;
      best_a = polished;
    }
    report.iterations += used;
    report.objective_history.insert(report.objective_history.end(), used, best_E);
  }
  a = best_a;
  report.objective = best_E;
  report.converged = best_E <= stop_objective;
}

}  // namespace kinema

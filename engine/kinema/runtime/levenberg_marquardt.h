#pragma once
// Levenberg–Marquardt (damped Gauss–Newton) inverse kinematics for several end
// effectors at once, with joint limits, on the analytic Jacobian.
//
// Each iteration linearises the residual r of the goals (ik_residual.h:
// weighted tip positions and frame orientations), r(a + δ) ≈ r + J δ, and solves
//   (J_Fᵀ J_F + λ I) δ_F = −J_Fᵀ r
// over the free angles F (or its twin, δ_F = −J_Fᵀ (J_F J_Fᵀ + λ I)⁻¹ r, when
// there are fewer residuals than free angles). With position goals only and
// unit weights, r = x − q. An angle is not free when
// its limits are equal, or when it sits on a limit and the gradient pushes it
// outwards (the active set), so that steps slide along the limits instead of
// being cut short by them. An angle that δ would carry past a limit is pinned
// on it, and the system is solved again on the angles left free for the
// residual that pin leaves (r + J_p δ_p), up to 4 solves an iteration: the
// other angles make up for the pinned one where clamping would bend the step
// out of shape (the default figure with head, hands and ankles as effectors,
// each with an orientation, 100 goals from rest in 1000 iterations: 60%
// reached with clamped steps, 97% with 2 solves, 99% with 4).
// The trial a + δ is clamped into the limits (after the last solve) and kept
// only when it lowers E; λ follows Nielsen's rule (shrink by
// max(1/3, 1 − (2ρ − 1)³) on success with gain ratio ρ, grow by 2, 4, 8, ... on
// failure). Unreachable targets therefore settle at a stationary pose of E,
// the closest reachable one along the way, with every value finite.
//
// A descent ends when E ≤ stop_objective (converged), when the step is below
// 1e-12 relative to the angles, when λ has grown past any useful value (no
// decreasing step exists), when the projected gradient vanishes, or when it
// stalls (4 accepted steps in a row each cutting E by less than 10%; Gauss–
// Newton converges fast onto a goal it can reach, so this means a minimum
// above zero). Joint limits make such local minima common on real rigs (a
// lamp twisted the wrong way round cannot untwist past its limit), so the
// solver then restarts from angles drawn uniformly within the limits (free
// angles within ±180°) by a fixed-seed generator. With several effectors,
// every other restart redraws only the bones that move nothing but the
// effectors that missed (those with at least a tenth of the worst one's share
// of E), keeping the limbs that reached their goals; and the first descent
// starts from the topmost bone above every effector turned towards the goals
// (align_shared_bones.h) when that lowers E, so that a body facing away
// from its goals need not turn in small damped steps. Restarts use up to 3/4 of
// max_iters; the rest polishes the best pose without the stall test, which an
// unreachable goal needs to settle precisely. It returns the best pose of all
// descents (with orientation goals, each restart from the better of two
// draws).
//
// Bones marked held keep their start angles (a chain length: only the bones
// of some effector's chain move). Poles are secondary: with iterations left
// after the primary goals, half of them descend on the primary rows plus the
// pole rows (weight kPoleRowScale², ik_residual.h) from the best pose, the rest
// polish that pose on the primary rows alone, and the result is kept only when
// its E is no higher than before (or within stop_objective).
//
// Inputs:
//   skeleton        #bones list of bones (rest frames, lengths, limits)
//   goals           effectors, their goal positions and orientations, weights,
//                   poles and held bones (ik_residual.h), already validated
//   max_iters       iterations at most, in all descents (each solves the damped
//                   system up to 4 times, by Cholesky, pivoted LDLᵀ where that fails)
//   stop_objective  E at which the goals count as reached
//   a               3·#bones start angles, degrees (projected into the limits first)
// Outputs:
//   a               3·#bones solved angles, within the limits
//   report          iterations, converged, objective and its history
// Throws kinema::Error on a parent cycle or an out-of-range parent.
#include <Eigen/Core>
#include <vector>

#include "kinema/runtime/bone.h"
#include "kinema/runtime/ik_residual.h"

namespace kinema {

struct LevenbergMarquardtReport {
  int iterations = 0;      // in all descents
  int starts = 0;          // descents run: 1 + restarts
  bool converged = false;  // E ≤ stop_objective
  double objective = 0.0;  // E at the returned angles
  // 1 + iterations values: E at the start, then the best E so far after each
  // iteration (never increasing: steps that raise E are rejected, and a restart
  // that starts higher does not replace the best pose); the pole phase's
  // iterations record E of the pose returned, which may sit higher, within
  // stop_objective
  std::vector<double> objective_history;
};

void levenberg_marquardt(const Skeleton& skeleton, const IkGoals& goals, const int max_iters,
                         const double stop_objective, Eigen::VectorXd& a,
                         LevenbergMarquardtReport& report);

}  // namespace kinema

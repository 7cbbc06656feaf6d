#pragma once
// The weighted residual of IK goals and its Jacobian, what Levenberg–Marquardt
// drives to zero (SPEC §3).
//
// Rows, effector by effector in the order given:
//   position     √w_p · (x_b − q)                 3 rows per effector
//   orientation  √w_r · L · log(R_b · Qᵀ)          3 rows per oriented effector
//   pole         √w_pole · L · (m̂⊥ − p̂⊥)          3 rows per pole, only when asked
// x_b is the tip of bone b, R_b the rotation of its frame T_b · rest_T_b, Q the
// goal rotation, log the rotation vector (radians), so that L (the model size)
// gives orientation rows the units of position rows: a turn of φ radians
// weighs as much as a miss of φ·L. E = ‖residual‖² is therefore
//   Σ w_p ‖x_b − q‖² + Σ w_r L² ‖log(R_b Qᵀ)‖²  (+ the pole terms),
// and with unit weights and no orientation it is SPEC §3's E exactly.
//
// Jacobian columns per degree: a joint axis a through p_j (see
// analytic_kinematics_jacobian.h) moves the tip by a × (x − p_j) and turns the
// frame at angular velocity a, which changes log(R Qᵀ) = φ by J_l⁻¹(φ) · a, with
// J_l⁻¹(φ) = I − ½[φ]× + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [φ]×², θ = ‖φ‖, the
// inverse left Jacobian of SO(3): exact, not a small-error approximation.
//
// Pole of a chain c_0 (top) … c_{N−1} (the effector): root r = joint of c_0,
// middle m = joint of c_{N/2}, end x = the effector's tip, u = (x − r)/‖x − r‖;
// m⊥ and p⊥ are m − r and pole − r with their u parts removed. The residual is
// zero when the middle joint lies in the plane of r, x and the pole, on the
// pole's side (and, having no direction, when the chain or the pole is on the
// line r–x). Its Jacobian is the chain rule through u, m⊥ and p⊥ of the
// tip's and the joints' motions (a joint moves a bone's joint only from above
// it).
#include <Eigen/Core>
#include <vector>

#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/bone.h"

namespace kinema {

struct IkGoals {
  Eigen::VectorXi effectors;              // #k bones whose tips (and frames) are constrained
  Eigen::VectorXd positions;              // 3·#k goal tips, pose space
  Eigen::VectorXd position_weights;       // #k, ≥ 0
  std::vector<int> oriented;              // #o indices into effectors with a goal rotation
  std::vector<Eigen::Matrix3d> rotations; // #o goal rotations of the bones' frames, pose space
  Eigen::VectorXd rotation_weights;       // #o, ≥ 0
  std::vector<int> pole_root;             // #p top bone of each pole's chain
  std::vector<int> pole_middle;           // #p bone whose joint is the chain's middle
  std::vector<int> pole_end;              // #p effector bone of the chain
  std::vector<Eigen::Vector3d> poles;     // #p pole points, pose space
  std::vector<bool> held;                 // #bones, or empty: bones that keep their start angles
  double size = 1.0;                      // L, the model size
};

// Square root of the weight of pole rows against primary rows of weight 1.
constexpr double kPoleRowScale = 0.1;

class IkResidual {
 public:
  // with_poles: include the pole rows (the secondary descent) or not.
  IkResidual(const Skeleton& skeleton, const IkGoals& goals, bool with_poles);

  Eigen::Index rows() const { return rows_; }

  // Residual r (rows()) and, when J is not null, its Jacobian (rows() × 3·#bones,
  // per degree) at stacked angles A, degrees. r and J are resized only when
  // their size differs.
  void evaluate(const Eigen::VectorXd& A, Eigen::VectorXd& r, Eigen::MatrixXd* J);

  // Joint frames, tips and axes at the angles of the last evaluate().
  const KinematicsWorkspace& workspace() const { return work_; }

 private:
  // The pole rows of r and, when J is not null, of J, from work_.
  void pole_rows(Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* J) const;

  const Skeleton& skeleton_;
  const IkGoals& goals_;
  const bool with_poles_;
  Eigen::Index rows_;
  Eigen::Index pole_offset_;
  KinematicsWorkspace work_;
  std::vector<Eigen::Vector3d> phi_;  // #o rotation vectors of the last evaluation
};

}  // namespace kinema

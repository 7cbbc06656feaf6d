#include "kinema/runtime/ik_residual.h"

#include <Eigen/Geometry>
#include <cmath>

namespace kinema {

namespace {

constexpr double kToRadians = M_PI / 180.0;

// Rotation vector of a rotation matrix, radians.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd angle_axis(R);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// J_l⁻¹(φ), see the header. The coefficient of [φ]×² is written with
// cot(θ/2) = (1 + cos θ)/sin θ, finite up to θ = π, and by its series near 0,
// where the closed form cancels.
Eigen::Matrix3d inverse_left_jacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double coefficient =
      theta < 1e-2 ? 1.0 / 12.0 + theta * theta / 720.0
                   : 1.0 / (theta * theta) - std::cos(theta / 2) / (2 * theta * std::sin(theta / 2));
  const Eigen::Matrix3d K = cross_matrix(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * K + coefficient * K * K;
}

// v without its component along the unit vector u.
Eigen::Vector3d across(const Eigen::Vector3d& v, const Eigen::Vector3d& u) { return v - u * u.dot(v); }

}  // namespace

IkResidual::IkResidual(const Skeleton& skeleton, const IkGoals& goals, const bool with_poles)
    : skeleton_(skeleton),
      goals_(goals),
      with_poles_(with_poles && !goals.poles.empty()),
      rows_(3 * goals.effectors.size() + 3 * static_cast<Eigen::Index>(goals.oriented.size())),
      pole_offset_(rows_),
      work_(skeleton) {
  if (with_poles_) rows_ += 3 * static_cast<Eigen::Index>(goals.poles.size());
}

void IkResidual::evaluate(const Eigen::VectorXd& A, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  pose_joint_frames(skeleton_, A, work_);
  if (r.size() != rows_) r.resize(rows_);
  const Eigen::Index k = goals_.effectors.size();
  for (Eigen::Index e = 0; e < k; ++e)
    r.segment<3>(3 * e) =
        (work_.tip[goals_.effectors(e)] - goals_.positions.segment<3>(3 * e)) * std::sqrt(goals_.position_weights(e));
  phi_.resize(goals_.oriented.size());
  for (size_t o = 0; o < goals_.oriented.size(); ++o) {
    const int bone = goals_.effectors(goals_.oriented[o]);
    phi_[o] = rotation_log(work_.frame[bone] * goals_.rotations[o].transpose());
    r.segment<3>(3 * k + 3 * o) = phi_[o] * (std::sqrt(goals_.rotation_weights(o)) * goals_.size);
  }
  if (!J) {
    if (with_poles_) pole_rows(r.segment(pole_offset_, rows_ - pole_offset_), nullptr);
    return;
  }

  const Eigen::Index columns = 3 * static_cast<Eigen::Index>(skeleton_.size());
  if (J->rows() != rows_ || J->cols() != columns) J->resize(rows_, columns);
  J->setZero();
  for (Eigen::Index e = 0; e < k; ++e) {
    const Eigen::Vector3d tip = work_.tip[goals_.effectors(e)];
    const double w = std::sqrt(goals_.position_weights(e));
    for (int j = goals_.effectors(e); j >= 0; j = skeleton_[j].parent) {
      const Eigen::Vector3d arm = tip - work_.joint[j];
      for (int d = 0; d < 3; ++d)
        J->block<3, 1>(3 * e, 3 * j + d) = (work_.axes[j].col(d).cross(arm) * kToRadians) * w;
    }
  }
  for (size_t o = 0; o < goals_.oriented.size(); ++o) {
    const Eigen::Matrix3d turn =
        inverse_left_jacobian(phi_[o]) * (std::sqrt(goals_.rotation_weights(o)) * goals_.size * kToRadians);
    for (int j = goals_.effectors(goals_.oriented[o]); j >= 0; j = skeleton_[j].parent)
      J->block<3, 3>(3 * k + 3 * static_cast<Eigen::Index>(o), 3 * j) = turn * work_.axes[j];
  }
  if (with_poles_) pole_rows(r.segment(pole_offset_, rows_ - pole_offset_), J);
}

void IkResidual::pole_rows(Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* J) const {
  const double tiny = 1e-9 * goals_.size;
  const double scale = kPoleRowScale * goals_.size;
  for (size_t p = 0; p < goals_.poles.size(); ++p) {
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(p);
    r.segment<3>(row).setZero();
    const Eigen::Vector3d root = work_.joint[goals_.pole_root[p]];
    const Eigen::Vector3d tip = work_.tip[goals_.pole_end[p]];
    const Eigen::Vector3d middle = work_.joint[goals_.pole_middle[p]];
    const Eigen::Vector3d line = tip - root;
    const double reach = line.norm();
    if (reach <= tiny) continue;
    const Eigen::Vector3d u = line / reach;
    const Eigen::Vector3d v = middle - root, w = goals_.poles[p] - root;
    const Eigen::Vector3d m = across(v, u), q = across(w, u);
    const double m_norm = m.norm(), q_norm = q.norm();
    if (m_norm <= tiny || q_norm <= tiny) continue;
    const Eigen::Vector3d m_hat = m / m_norm, q_hat = q / q_norm;
    r.segment<3>(row) = (m_hat - q_hat) * scale;
    if (!J) continue;
    // Each joint moves the tip, and the middle and root joints once it is
    // above them (a bone's joint moves with its ancestors only); the rest is
    // the chain rule through u, m and q.
    bool moves_middle = false, moves_root = false;
    for (int j = goals_.pole_end[p]; j >= 0; j = skeleton_[j].parent) {
      for (int d = 0; d < 3; ++d) {
        const Eigen::Vector3d axis = work_.axes[j].col(d) * kToRadians;
        const Eigen::Vector3d tip_dot = axis.cross(tip - work_.joint[j]);
        const Eigen::Vector3d middle_dot =
            moves_middle ? Eigen::Vector3d(axis.cross(middle - work_.joint[j])) : Eigen::Vector3d::Zero();
        const Eigen::Vector3d root_dot =
            moves_root ? Eigen::Vector3d(axis.cross(root - work_.joint[j])) : Eigen::Vector3d::Zero();
        const Eigen::Vector3d u_dot = across(tip_dot - root_dot, u) / reach;
        const Eigen::Vector3d v_dot = middle_dot - root_dot, w_dot = -root_dot;
        const Eigen::Vector3d m_dot = v_dot - u_dot * u.dot(v) - u * (u_dot.dot(v) + u.dot(v_dot));
        const Eigen::Vector3d q_dot = w_dot - u_dot * u.dot(w) - u * (u_dot.dot(w) + u.dot(w_dot));
        J->block<3, 1>(pole_offset_ + row, 3 * j + d) =
            (across(m_dot, m_hat) / m_norm - across(q_dot, q_hat) / q_norm) * scale;
      }
      if (j == goals_.pole_middle[p]) moves_middle = true;
      if (j == goals_.pole_root[p]) moves_root = true;
    }
  }
}

}  // namespace kinema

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

// v without its component along the unit vector u, and its length.
Eigen::Vector3d across(const Eigen::Vector3d& v, const Eigen::Vector3d& u) { return v - u * u.dot(v); }

}  // namespace

IkResidual::IkResidual(const Skeleton& skeleton, const IkGoals& goals, const bool with_poles)
    : skeleton_(skeleton),
      goals_(goals),
      with_poles_(with_poles && !goals.poles.empty()),
      rows_(3 * goals.effectors.size() + 3 * static_cast<Eigen::Index>(goals.oriented.size())),
      pole_offset_(rows_),
      work_(skeleton),
      probe_(with_poles_ ? work_ : KinematicsWorkspace(Skeleton())) {
  if (with_poles_) rows_ += 3 * static_cast<Eigen::Index>(goals.poles.size());
}

void IkResidual::evaluate(const Eigen::VectorXd& A, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  pose_joint_frames(skeleton_, A, work_);
  if (r.size() != rows_) r.resize(rows_);
  const Eigen::Index k = goals_.effectors.size();
  for (Eigen::Index e = 0; e < k; ++e)
    r.segment<3>(3 * e) =
        (work_.tip[goals_.effectors(e)] - goals_.positions.segment<3>(3 * e)) * std::sqrt(goals_.position_weights(e));
  std::vector<Eigen::Vector3d> phi(goals_.oriented.size());
  for (size_t o = 0; o < goals_.oriented.size(); ++o) {
    const int bone = goals_.effectors(goals_.oriented[o]);
    phi[o] = rotation_log(work_.frame[bone] * goals_.rotations[o].transpose());
    r.segment<3>(3 * k + 3 * o) = phi[o] * (std::sqrt(goals_.rotation_weights(o)) * goals_.size);
  }
  if (with_poles_) pole_rows(work_, r.segment(pole_offset_, rows_ - pole_offset_));
  if (!J) return;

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
        inverse_left_jacobian(phi[o]) * (std::sqrt(goals_.rotation_weights(o)) * goals_.size * kToRadians);
    for (int j = goals_.effectors(goals_.oriented[o]); j >= 0; j = skeleton_[j].parent)
      J->block<3, 3>(3 * k + 3 * static_cast<Eigen::Index>(o), 3 * j) = turn * work_.axes[j];
  }
  if (!with_poles_) return;
  // Central differences, column by column, on the probe workspace so that
  // work_ keeps the pose at A.
  const double h = 1e-4;
  probe_angles_ = A;
  for (Eigen::Index c = 0; c < columns; ++c) {
    probe_angles_(c) = A(c) + h;
    pose_joint_frames(skeleton_, probe_angles_, probe_);
    plus_.resize(rows_ - pole_offset_);
    pole_rows(probe_, plus_);
    probe_angles_(c) = A(c) - h;
    pose_joint_frames(skeleton_, probe_angles_, probe_);
    minus_.resize(rows_ - pole_offset_);
    pole_rows(probe_, minus_);
    probe_angles_(c) = A(c);
    J->col(c).segment(pole_offset_, rows_ - pole_offset_) = (plus_ - minus_) / (2 * h);
  }
}

void IkResidual::pole_rows(const KinematicsWorkspace& work, Eigen::Ref<Eigen::VectorXd> r) const {
  const double tiny = 1e-9 * goals_.size;
  for (size_t p = 0; p < goals_.poles.size(); ++p) {
    const Eigen::Vector3d root = work.joint[goals_.pole_root[p]];
    const Eigen::Vector3d line = work.tip[goals_.pole_end[p]] - root;
    Eigen::Vector3d row = Eigen::Vector3d::Zero();
    if (line.norm() > tiny) {
      const Eigen::Vector3d u = line.normalized();
      const Eigen::Vector3d m = across(work.joint[goals_.pole_middle[p]] - root, u);
      const Eigen::Vector3d pole = across(goals_.poles[p] - root, u);
      if (m.norm() > tiny && pole.norm() > tiny)
        row = (m.normalized() - pole.normalized()) * (kPoleRowScale * goals_.size);
    }
    r.segment<3>(3 * static_cast<Eigen::Index>(p)) = row;
  }
}

}  // namespace kinema

#include "kinema/runtime/analytic_kinematics_jacobian.h"

#include <cmath>

#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/parents_first_order.h"

namespace kinema {

KinematicsWorkspace::KinematicsWorkspace(const Skeleton& skeleton)
    : order(parents_first_order(skeleton)),
      rest_inverse(skeleton.size()),
      rest_offset(skeleton.size()),
      linear(skeleton.size()),
      translation(skeleton.size()),
      joint(skeleton.size()),
      axes(skeleton.size()),
      frame(skeleton.size()),
      tip(skeleton.size()),
      scaled(skeleton.size(), 0) {
  for (size_t i = 0; i < skeleton.size(); ++i) {
    // rest_T is rigid, so its inverse is the transposed rotation.
    rest_inverse[i] = skeleton[i].rest_T.linear().transpose();
    rest_offset[i] = -rest_inverse[i] * skeleton[i].rest_T.translation();
  }
  for (const int i : order) {
    const Eigen::Matrix3d& m = skeleton[i].motion.linear();
    const bool rigid = (m.transpose() * m - Eigen::Matrix3d::Identity()).norm() < 1e-12;
    scaled[i] = !rigid || (skeleton[i].parent >= 0 && scaled[skeleton[i].parent]);
  }
}

void pose_joint_frames(const Skeleton& skeleton, const Eigen::VectorXd& A,
                       KinematicsWorkspace& work) {
  const double to_radians = M_PI / 180.0;
  for (const int i : work.order) {
    const Bone& bone = skeleton[i];
    const double c1 = std::cos(A(3 * i) * to_radians), s1 = std::sin(A(3 * i) * to_radians);
    const double c2 = std::cos(A(3 * i + 1) * to_radians), s2 = std::sin(A(3 * i + 1) * to_radians);
    const double c3 = std::cos(A(3 * i + 2) * to_radians), s3 = std::sin(A(3 * i + 2) * to_radians);
    Eigen::Matrix3d Rx3, Rz2, Rx1;
    Rx3 << 1, 0, 0, 0, c3, -s3, 0, s3, c3;
    Rz2 << c2, -s2, 0, s2, c2, 0, 0, 0, 1;
    Rx1 << 1, 0, 0, 0, c1, -s1, 0, s1, c1;

    // M = T_parent · motion · rest_T
    Eigen::Matrix3d M_linear = bone.motion.linear() * bone.rest_T.linear();
    Eigen::Vector3d M_translation = bone.motion * bone.rest_T.translation();
    if (bone.parent >= 0) {
      M_translation = work.linear[bone.parent] * M_translation + work.translation[bone.parent];
      M_linear = work.linear[bone.parent] * M_linear;
    }
    const Eigen::Matrix3d M3 = M_linear * Rx3;
    const Eigen::Matrix3d M32 = M3 * Rz2;
    const Eigen::Matrix3d MR = M32 * Rx1;
    work.axes[i].col(0) = M32.col(0);
    work.axes[i].col(1) = M3.col(2);
    work.axes[i].col(2) = M_linear.col(0);
    // Under a scaled frame M = s·Q the derivative is (Q·axis) × arm: unit axes.
    if (work.scaled[i]) work.axes[i].colwise().normalize();
    work.joint[i] = M_translation;
    // T_i = M · R · rest_T⁻¹; the tip is M · R · (length, 0, 0).
    work.linear[i] = MR * work.rest_inverse[i];
    work.translation[i] = MR * work.rest_offset[i] + M_translation;
    work.tip[i] = M_translation + bone.length * MR.col(0);
    work.frame[i] = MR;
    if (work.scaled[i]) work.frame[i].colwise().normalize();
  }
}

void tips_and_jacobian(const Skeleton& skeleton, const Eigen::VectorXd& A,
                       const Eigen::VectorXi& b, KinematicsWorkspace& work, Eigen::VectorXd& x,
                       Eigen::MatrixXd* J) {
  const double to_radians = M_PI / 180.0;
  pose_joint_frames(skeleton, A, work);
  const Eigen::Index k = b.size();
  if (x.size() != 3 * k) x.resize(3 * k);
  for (Eigen::Index e = 0; e < k; ++e) x.segment<3>(3 * e) = work.tip[b(e)];
  if (!J) return;

  const Eigen::Index columns = 3 * static_cast<Eigen::Index>(skeleton.size());
  if (J->rows() != 3 * k || J->cols() != columns) J->resize(3 * k, columns);
  J->setZero();
  for (Eigen::Index e = 0; e < k; ++e) {
    const Eigen::Vector3d tip = work.tip[b(e)];
    for (int j = b(e); j >= 0; j = skeleton[j].parent) {
      const Eigen::Vector3d arm = tip - work.joint[j];
      for (int d = 0; d < 3; ++d)
        J->block<3, 1>(3 * e, 3 * j + d) = work.axes[j].col(d).cross(arm) * to_radians;
    }
  }
}

void analytic_kinematics_jacobian(const Skeleton& skeleton, const Eigen::VectorXi& b,
                                  Eigen::MatrixXd& J) {
  KinematicsWorkspace work(skeleton);
  Eigen::VectorXd x;
  tips_and_jacobian(skeleton, skeleton_angles(skeleton), b, work, x, &J);
}

}  // namespace kinema

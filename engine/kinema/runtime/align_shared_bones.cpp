#include "kinema/runtime/align_shared_bones.h"

#include <Eigen/SVD>
#include <vector>

#include "kinema/runtime/analytic_kinematics_jacobian.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/xzx_angles_near.h"

namespace kinema {

Eigen::VectorXd align_shared_bones(const Skeleton& skeleton, const IkGoals& goals,
                                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                   const Eigen::VectorXd& a, const KinematicsWorkspace& posed) {
  const Eigen::Index k = goals.effectors.size();
  if (k < 2) return a;
  std::vector<Eigen::Index> moved(skeleton.size(), 0);  // effectors each bone moves
  for (Eigen::Index e = 0; e < k; ++e)
    for (int j = goals.effectors(e); j >= 0; j = skeleton[j].parent) ++moved[j];
  Eigen::VectorXd aligned = a;
  // The topmost of them that can turn: a turn about its joint carries all
  // the others.
  for (const int j : posed.order) {
    if (moved[j] != k || (lo.segment<3>(3 * j).array() == hi.segment<3>(3 * j).array()).all()) continue;
    // A glTF clip's scale here or above leaves no rotation to turn by.
    if (posed.scaled[j]) break;
    const Eigen::Vector3d pivot = posed.joint[j];
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (Eigen::Index e = 0; e < k; ++e)
      H += goals.position_weights(e) * (posed.tip[goals.effectors(e)] - pivot) *
           (goals.positions.segment<3>(3 * e) - pivot).transpose();
    if (H.isZero(0.0)) break;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d reflect = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) reflect(2, 2) = -1.0;
    const Eigen::Matrix3d turn = svd.matrixV() * reflect * svd.matrixU().transpose();
    // The turn in pose space about the joint, as the bone's own rotation:
    // T_parent · motion · rest_T · R · rest_T⁻¹ turned by W is R' = Mᵀ W M R,
    // with M the rotation of T_parent · motion · rest_T.
    const int parent = skeleton[j].parent;
    const Eigen::Matrix3d M = (parent >= 0 ? posed.linear[parent] : Eigen::Matrix3d::Identity()) *
                              skeleton[j].motion.linear() * skeleton[j].rest_T.linear();
    const Eigen::Vector3d angles = aligned.segment<3>(3 * j);
    const Eigen::Matrix3d R = M.transpose() * turn * M * euler_angles_to_transform(angles).linear();
    aligned.segment<3>(3 * j) =
        xzx_angles_near(R, angles).cwiseMax(lo.segment<3>(3 * j)).cwiseMin(hi.segment<3>(3 * j));
    break;
  }
  return aligned;
}

}  // namespace kinema

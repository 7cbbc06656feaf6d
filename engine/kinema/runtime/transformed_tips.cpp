#include "kinema/runtime/transformed_tips.h"

#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

Eigen::Vector3d rest_tip(const Bone& bone) {
  return bone.rest_T * Eigen::Vector3d(bone.length, 0.0, 0.0);
}

Eigen::VectorXd transformed_tips(const Skeleton& skeleton, const Transforms& T,
                                 const Eigen::VectorXi& b) {
  Eigen::VectorXd tips(3 * b.size());
  for (Eigen::Index k = 0; k < b.size(); ++k)
    tips.segment<3>(3 * k) = T[b(k)] * rest_tip(skeleton[b(k)]);
  return tips;
}

Eigen::VectorXd transformed_tips(const Skeleton& skeleton, const Eigen::VectorXi& b) {
  Transforms T;
  forward_kinematics(skeleton, T);
  return transformed_tips(skeleton, T, b);
}

}  // namespace kinema

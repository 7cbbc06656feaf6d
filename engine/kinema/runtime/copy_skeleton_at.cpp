#include "kinema/runtime/copy_skeleton_at.h"

#include <cassert>

namespace kinema {

Skeleton copy_skeleton_at(const Skeleton& skeleton, const Eigen::VectorXd& A) {
  assert(A.size() == 3 * static_cast<Eigen::Index>(skeleton.size()));
  Skeleton copy = skeleton;
  for (size_t i = 0; i < copy.size(); ++i) copy[i].xzx = A.segment<3>(3 * i);
  return copy;
}

Eigen::VectorXd skeleton_angles(const Skeleton& skeleton) {
  Eigen::VectorXd A(3 * skeleton.size());
  for (size_t i = 0; i < skeleton.size(); ++i) A.segment<3>(3 * i) = skeleton[i].xzx;
  return A;
}

}  // namespace kinema

#include "kinema/runtime/euler_angles_to_transform.h"

#include <cmath>

namespace kinema {

Eigen::Affine3d euler_angles_to_transform(const Eigen::Vector3d& xzx) {
  const double to_radians = M_PI / 180.0;
  Eigen::Affine3d R = Eigen::Affine3d::Identity();
  R.linear() = (Eigen::AngleAxisd(xzx(2) * to_radians, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(xzx(1) * to_radians, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(xzx(0) * to_radians, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return R;
}

}  // namespace kinema

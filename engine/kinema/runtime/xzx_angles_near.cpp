#include "kinema/runtime/xzx_angles_near.h"

#include <cmath>

namespace kinema {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

// `angle` plus the multiple of 360 that brings it nearest `target`.
double wrapped_near(double angle, double target) { return angle + 360.0 * std::round((target - angle) / 360.0); }

Eigen::Vector3d wrapped_near(const Eigen::Vector3d& angles, const Eigen::Vector3d& target) {
  return {wrapped_near(angles[0], target[0]), wrapped_near(angles[1], target[1]), wrapped_near(angles[2], target[2])};
}

}  // namespace

Eigen::Vector3d xzx_angles_near(const Eigen::Matrix3d& R, const Eigen::Vector3d& near) {
  // R = Rx(c)·Rz(b)·Rx(a): R00 = cos b, (R10, R20) = sin b (cos c, sin c),
  // (R01, R02) = sin b (−cos a, sin a).
  const double sin_bend = std::hypot(R(1, 0), R(2, 0));
  const double bend = std::atan2(sin_bend, R(0, 0)) * kDegrees;  // in [0, 180]
  if (sin_bend < 1e-12) {
    // Bend 0 or 180: Rx(c)·Rz(b)·Rx(a) is Rx(c ± a)·Rz(b); keep the first twist.
    // At 180, Rz(180)·Rx(a) = Rx(−a)·Rz(180), and Rz(180) negates the y column.
    const double first = near[0];
    const bool straight = R(0, 0) > 0;
    const double turn = straight ? std::atan2(R(2, 1), R(1, 1)) * kDegrees     // c + a
                                 : std::atan2(-R(2, 1), -R(1, 1)) * kDegrees;  // c − a
    const double second = straight ? turn - first : turn + first;
    return wrapped_near(Eigen::Vector3d(first, bend, second), near);
  }
  const double first = std::atan2(R(0, 2), -R(0, 1)) * kDegrees, second = std::atan2(R(2, 0), R(1, 0)) * kDegrees;
  const Eigen::Vector3d a = wrapped_near(Eigen::Vector3d(first, bend, second), near);
  const Eigen::Vector3d b = wrapped_near(Eigen::Vector3d(first + 180.0, -bend, second + 180.0), near);
  return (a - near).squaredNorm() <= (b - near).squaredNorm() ? a : b;
}

}  // namespace kinema

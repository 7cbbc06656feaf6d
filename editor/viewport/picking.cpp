#include "editor/viewport/picking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinema::editor {

void bone_segment(const Bone& bone, const Eigen::Affine3d& T, Eigen::Vector3d& tail, Eigen::Vector3d& tip) {
  tail = T * bone.rest_T * Eigen::Vector3d::Zero();
  tip = T * bone.rest_T * Eigen::Vector3d(bone.length, 0, 0);
}

int pick_bone(const Skeleton& skeleton, const Transforms& T, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
  int best = -1;
  double best_along = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    Eigen::Vector3d a, b;
    bone_segment(skeleton[i], T[i], a, b);
    const double radius = std::max(0.1 * skeleton[i].length, 1e-9);
    // Closest points between the ray o + s·d (s ≥ 0) and the segment a + u·(b − a), u in [0, 1].
    const Eigen::Vector3d e = b - a, w = origin - a;
    const double ee = e.dot(e), de = direction.dot(e), dw = direction.dot(w), ew = e.dot(w);
    const double denominator = ee - de * de;
    double u = denominator > 1e-12 * std::max(ee, 1e-300) ? (ew - de * dw) / denominator : 0.0;
    u = ee > 0 ? std::clamp(u, 0.0, 1.0) : 0.0;
    const double s = std::max(0.0, (a + u * e - origin).dot(direction));
    // Re-project onto the segment from the ray point for the clamped case.
    const Eigen::Vector3d on_ray = origin + s * direction;
    if (ee > 0) u = std::clamp((on_ray - a).dot(e) / ee, 0.0, 1.0);
    const double distance = (on_ray - (a + u * e)).norm();
    if (distance <= radius && s < best_along) {
      best_along = s;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace kinema::editor

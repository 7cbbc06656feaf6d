#include "editor/bake_clip.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "kinema/runtime/error.h"
#include "kinema/runtime/transform_animation.h"

namespace kinema::editor {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

double nearest_turn(double angle, double near) { return angle + 360.0 * std::round((near - angle) / 360.0); }

Eigen::Vector3d wrapped_near(const Eigen::Vector3d& a, const Eigen::Vector3d& near) {
  return {nearest_turn(a[0], near[0]), a[1], nearest_turn(a[2], near[2])};
}

}  // namespace

Eigen::Vector3d rotation_to_xzx(const Eigen::Matrix3d& R, const Eigen::Vector3d& near) {
  // R = Rx(c)·Rz(b)·Rx(a) has R00 = cos b, (R01, R02) = sin b·(−cos a, sin a),
  // (R10, R20) = sin b·(cos c, sin c).
  const double b = std::acos(std::clamp(R(0, 0), -1.0, 1.0));
  const double sb = std::sin(b);
  double a, c;
  if (sb > 1e-9) {
    a = std::atan2(R(0, 2), -R(0, 1));
    c = std::atan2(R(2, 0), R(1, 0));
  } else {
    // Gimbal: only a + c (b = 0) or c − a (b = π) is defined; keep a from `near`.
    a = near[0] / kDegrees;
    const double sum_or_difference = R(0, 0) > 0 ? std::atan2(R(2, 1), R(1, 1)) : std::atan2(-R(2, 1), -R(1, 1));
    c = R(0, 0) > 0 ? sum_or_difference - a : sum_or_difference + a;
  }
  const Eigen::Vector3d first = wrapped_near(Eigen::Vector3d(a, b, c) * kDegrees, near);
  const Eigen::Vector3d second = wrapped_near(Eigen::Vector3d(a * kDegrees + 180.0, -b * kDegrees, c * kDegrees + 180.0), near);
  Eigen::Vector3d best = (first - near).squaredNorm() <= (second - near).squaredNorm() ? first : second;
  best[1] = nearest_turn(best[1], near[1]);
  return best;
}

std::vector<Track> bake_clip(const Model& rig, int clip, double rate) {
  if (clip < 0 || clip >= static_cast<int>(rig.clips.size()) || !rig.clips[clip].transforms)
    throw Error(rig.path, "clip " + std::to_string(clip), "is not a glTF clip that can be baked");
  if (!(rate > 0) || rate > 1000) throw Error(rig.path, "bake", "the sample rate must lie in (0, 1000] per second");
  const TransformAnimation& animation = *rig.clips[clip].transforms;
  const Skeleton& skeleton = rig.skeleton;
  const double start = animation.start, duration = animation.end - animation.start;
  const int samples = std::max(1, static_cast<int>(std::ceil(duration * rate - 1e-9))) + 1;

  std::vector<Track> tracks(skeleton.size());
  for (std::size_t i = 0; i < skeleton.size(); ++i) {
    tracks[i].bone = static_cast<int>(i);
    tracks[i].interpolation = Interpolation::Linear;
  }
  Transforms T;
  for (int k = 0; k < samples; ++k) {
    const double t = k + 1 == samples ? duration : duration * k / (samples - 1);
    sample_transform_animation(animation, start + t, T);
    for (std::size_t i = 0; i < skeleton.size(); ++i) {
      const Bone& bone = skeleton[i];
      // T_i = T_parent · rest_T · R · rest_T⁻¹, so R = rest_T⁻¹ · T_parent⁻¹ · T_i · rest_T.
      const Eigen::Affine3d parent = bone.parent >= 0 ? T[bone.parent] : Eigen::Affine3d::Identity();
      const Eigen::Matrix3d M = (bone.rest_T.inverse() * parent.inverse() * T[i] * bone.rest_T).linear();
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();  // nearest rotation: drops scale
      if (R.determinant() < 0) R = -R;
      const Eigen::Vector3d near = tracks[i].keys.empty() ? Eigen::Vector3d::Zero() : tracks[i].keys.back().second;
      tracks[i].keys.push_back({t, rotation_to_xzx(R, near)});
    }
  }
  return tracks;
}

}  // namespace kinema::editor

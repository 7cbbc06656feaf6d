#include "kinema/runtime/catmull_rom_interpolation.h"

#include <algorithm>
#include <cassert>

namespace kinema {

namespace {

// Index k of the segment [t_k, t_{k+1}] holding t, for t strictly inside the range.
size_t segment_of(const std::vector<Keyframe>& keys, double t) {
  const auto after = std::upper_bound(keys.begin(), keys.end(), t,
                                      [](double value, const Keyframe& key) { return value < key.first; });
  return static_cast<size_t>(after - keys.begin()) - 1;
}

Eigen::Vector3d tangent(const std::vector<Keyframe>& keys, size_t k) {
  const size_t lo = k == 0 ? 0 : k - 1;
  const size_t hi = std::min(k + 1, keys.size() - 1);
  return (keys[hi].second - keys[lo].second) / (keys[hi].first - keys[lo].first);
}

// True (with the value) when t is outside the keys or there is a single key.
bool clamped(const std::vector<Keyframe>& keys, double t, Eigen::Vector3d& value) {
  assert(!keys.empty());
  if (keys.size() == 1 || t <= keys.front().first) {
    value = keys.front().second;
    return true;
  }
  if (t >= keys.back().first) {
    value = keys.back().second;
    return true;
  }
  return false;
}

}  // namespace

Eigen::Vector3d catmull_rom_interpolation(const std::vector<Keyframe>& keyframes, double t) {
  Eigen::Vector3d value;
  if (clamped(keyframes, t, value)) return value;
  const size_t k = segment_of(keyframes, t);
  const double h = keyframes[k + 1].first - keyframes[k].first;
  const double s = (t - keyframes[k].first) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1;
  const double h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2;
  const double h11 = s3 - s2;
  return h00 * keyframes[k].second + h10 * h * tangent(keyframes, k) +
         h01 * keyframes[k + 1].second + h11 * h * tangent(keyframes, k + 1);
}

Eigen::Vector3d linear_interpolation(const std::vector<Keyframe>& keyframes, double t) {
  Eigen::Vector3d value;
  if (clamped(keyframes, t, value)) return value;
  const size_t k = segment_of(keyframes, t);
  const double s = (t - keyframes[k].first) / (keyframes[k + 1].first - keyframes[k].first);
  return (1 - s) * keyframes[k].second + s * keyframes[k + 1].second;
}

Eigen::Vector3d step_interpolation(const std::vector<Keyframe>& keyframes, double t) {
  Eigen::Vector3d value;
  if (clamped(keyframes, t, value)) return value;
  return keyframes[segment_of(keyframes, t)].second;
}

}  // namespace kinema

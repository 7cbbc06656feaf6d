#include "kinema/retargeting/retarget_job.h"

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "kinema/runtime/error.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/parents_first_order.h"
#include "kinema/runtime/xzx_angles_near.h"

namespace kinema {
namespace {

void reject(const std::string& place, const std::string& problem) { throw Error("retarget", place, problem); }

Eigen::Vector3d joint(const Bone& bone) { return bone.rest_T.translation(); }

// The target bones nearest below bone b that are mapped (through unmapped ones).
void mapped_descendants(const Skeleton& target, const std::vector<std::vector<int>>& children,
                        const std::vector<int>& map, int b, std::vector<int>& out) {
  for (const int c : children[b]) {
    if (map[c] >= 0) out.push_back(c);
    else mapped_descendants(target, children, map, c, out);
  }
}

// The rotation carrying the target's rest directions of bone t onto the
// source's (see the header).
Eigen::Matrix3d rest_alignment(const Skeleton& target, const Skeleton& source,
                               const std::vector<std::vector<int>>& children, const std::vector<int>& map, int t) {
  const int s = map[t];
  std::vector<int> below;
  mapped_descendants(target, children, map, t, below);
  std::vector<Eigen::Vector3d> from, to;
  for (const int c : below) {
    const Eigen::Vector3d u = joint(target[c]) - joint(target[t]), v = joint(source[map[c]]) - joint(source[s]);
    if (u.norm() > 0 && v.norm() > 0) {
      from.push_back(u.normalized());
      to.push_back(v.normalized());
    }
  }
  if (from.size() >= 2) {
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < from.size(); ++k) B += to[k] * from[k].transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
    // Two independent directions fix a rotation; in one line they fix only the arc.
    if (svd.singularValues()(1) > 1e-9 * svd.singularValues()(0)) {
      Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
      fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
      return svd.matrixU() * fix * svd.matrixV().transpose();
    }
  }
  if (from.empty()) {
    from.push_back(target[t].rest_T.linear().col(0));
    to.push_back(source[s].rest_T.linear().col(0));
  }
  return Eigen::Quaterniond::FromTwoVectors(from[0], to[0]).toRotationMatrix();
}

}  // namespace

void RetargetJob::Validate() const {
  if (!source || !target) reject("skeletons", "a source and a target skeleton are needed");
  if (source->empty() || target->empty()) reject("skeletons", "a skeleton has no bones");
  parents_first_order(*source);
  parents_first_order(*target);
  if (map.size() != target->size())
    reject("map", std::to_string(map.size()) + " entries for " + std::to_string(target->size()) + " target bones");
  std::vector<int> driving(source->size(), -1);
  bool any = false;
  for (std::size_t t = 0; t < map.size(); ++t) {
    const int s = map[t];
    const std::string place = "map[" + std::to_string(t) + "]";
    if (s < -1 || s >= static_cast<int>(source->size()))
      reject(place, "source bone " + std::to_string(s) + " does not exist (the source has " +
                        std::to_string(source->size()) + ")");
    if (s < 0) continue;
    if (driving[s] >= 0)
      reject(place, "source bone \"" + (*source)[s].name + "\" already drives target bone \"" +
                        (*target)[driving[s]].name + "\"");
    driving[s] = static_cast<int>(t);
    any = true;
  }
  if (!any) reject("map", "no target bone is mapped to a source bone");
  if (!source_pose) reject("source_pose", "no way to sample the source");
  if (times.empty()) reject("times", "no sample times");
  if (times.size() > kMaxRetargetSamples)
    reject("times", std::to_string(times.size()) + " samples, more than " + std::to_string(kMaxRetargetSamples));
  for (std::size_t k = 0; k < times.size(); ++k)
    if (!std::isfinite(times[k]) || times[k] < 0 || (k > 0 && !(times[k] > times[k - 1])))
      reject("times[" + std::to_string(k) + "]", "times must be finite, non-negative and strictly increasing");
  if (!std::isfinite(root_scale) || !(root_scale > 0)) reject("root_scale", "must be a finite positive number");
}

void RetargetJob::Run() {
  Validate();
  const Skeleton& src = *source;
  const Skeleton& dst = *target;
  const std::size_t n = dst.size();
  std::vector<std::vector<int>> children(n);
  for (std::size_t b = 0; b < n; ++b)
    if (dst[b].parent >= 0) children[dst[b].parent].push_back(static_cast<int>(b));
  const std::vector<int> order = parents_first_order(dst);

  std::vector<Eigen::Matrix3d> alignment(n, Eigen::Matrix3d::Identity());
  std::vector<char> map_root(n, 0);
  for (const int b : order) {
    if (map[b] < 0) continue;
    alignment[b] = rest_alignment(dst, src, children, map, b);
    bool above = false;
    for (int p = dst[b].parent; p >= 0 && !above; p = dst[p].parent) above = map[p] >= 0;
    map_root[b] = !above;
  }

  tracks.clear();
  translation_tracks.clear();
  std::vector<int> track_of(n, -1), offset_of(n, -1);
  for (std::size_t b = 0; b < n; ++b) {
    if (map[b] < 0) continue;
    track_of[b] = static_cast<int>(tracks.size());
    tracks.push_back({static_cast<int>(b), interpolation, {}});
    tracks.back().keys.reserve(times.size());
    if (map_root[b]) {
      offset_of[b] = static_cast<int>(translation_tracks.size());
      translation_tracks.push_back({static_cast<int>(b), interpolation, {}});
      translation_tracks.back().keys.reserve(times.size());
    }
  }

  Transforms source_T, T(n);
  std::vector<Eigen::Vector3d> previous(n);
  for (std::size_t b = 0; b < n; ++b) previous[b] = dst[b].xzx;
  for (const double t : times) {
    source_T.clear();
    source_pose(t, source_T);
    if (source_T.size() != src.size())
      reject("source_pose", std::to_string(source_T.size()) + " transforms at " + std::to_string(t) + " s for " +
                                std::to_string(src.size()) + " source bones");
    for (const Eigen::Affine3d& A : source_T)
      if (!A.matrix().allFinite()) reject("source_pose", "a transform at " + std::to_string(t) + " s is not finite");
    for (const int b : order) {
      const Bone& bone = dst[b];
      const Eigen::Affine3d parent = bone.parent < 0 ? Eigen::Affine3d::Identity() : T[bone.parent];
      Eigen::Affine3d motion = Eigen::Affine3d::Identity();
      Eigen::Vector3d xzx = bone.xzx;
      if (map[b] >= 0) {
        const Eigen::Affine3d& S = source_T[map[b]];
        const Eigen::Matrix3d R = S.rotation() * alignment[b];
        const Eigen::Matrix3d rest_R = bone.rest_T.linear();
        const Eigen::Matrix3d local = rest_R.transpose() * parent.rotation().transpose() * R * rest_R;
        xzx = xzx_angles_near(local, previous[b]);
        previous[b] = xzx;
        tracks[track_of[b]].keys.push_back({t, xzx});
        if (map_root[b]) {
          const Eigen::Vector3d source_joint = joint(src[map[b]]);
          const Eigen::Vector3d goal = joint(bone) + root_scale * (S * source_joint - source_joint);
          const Eigen::Vector3d offset = parent.inverse() * goal - joint(bone);
          translation_tracks[offset_of[b]].keys.push_back({t, offset});
          motion.translation() = offset;
        }
      }
      // Forward kinematics of the keyed angles, as forward_kinematics computes it.
      const Eigen::Affine3d local = bone.rest_T * euler_angles_to_transform(xzx) * bone.rest_T.inverse(Eigen::Isometry);
      T[b] = (bone.parent < 0 ? motion : parent * motion) * local;
    }
  }
}

}  // namespace kinema

#include "kinema/runtime/compact_skin.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "kinema/runtime/bounding_box_diagonal.h"

namespace kinema {

namespace {

constexpr int kStrides[] = {1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 24, 32};

struct Influence {
  int bone;
  double weight;
};

// The bound of compact_skin.h on |T_k v − T_j v|: twice the distances from v
// to the joints on the tree path between bones j and k.
class PathBound {
 public:
  explicit PathBound(const Skeleton& skeleton) : skeleton_(skeleton), depth_(skeleton.size(), -1) {
    for (std::size_t i = 0; i < skeleton.size(); ++i) depth(static_cast<int>(i));
  }

  double operator()(int j, int k, const Eigen::Vector3d& v) const {
    double sum = 0.0;
    while (j != k) {
      int& deeper = (k < 0 || (j >= 0 && depth_[j] >= depth_[k])) ? j : k;
      sum += (v - skeleton_[deeper].rest_T.translation()).norm();
      deeper = skeleton_[deeper].parent;
    }
    return 2.0 * sum;
  }

 private:
  // Parents are acyclic (loaders check it); a root has depth 0.
  int depth(int i) {
    if (depth_[i] < 0) depth_[i] = skeleton_[i].parent < 0 ? 0 : depth(skeleton_[i].parent) + 1;
    return depth_[i];
  }

  const Skeleton& skeleton_;
  std::vector<int> depth_;
};

// Everything per vertex: statistics, renormalising, the bound-checked drop.
class Compactor {
 public:
  Compactor(const Skeleton& skeleton, const Eigen::MatrixXd& V, int max_influences, CompactSkin& skin)
      : bound_(skeleton), V_(V), max_(max_influences), bone_count_(static_cast<int>(skeleton.size())),
        skin_(skin) {
    assert(max_influences >= 1 && max_influences <= kMaxInfluences);
    skin_ = CompactSkin();
    skin_.size = bounding_box_diagonal(V);
    tolerance_ = kDropTolerance * skin_.size;
    per_vertex_.resize(V.rows());
  }

  // Takes vertex j's non-zero influences (each bone once). Returns true when
  // their sum was off 1 by more than 1e-3.
  bool add(Eigen::Index j, std::vector<Influence> influences) {
    double sum = 0.0;
    for (const Influence& in : influences) {
      sum += in.weight;
      if (in.weight < 0.0) {
        ++skin_.negative_weights;
        skin_.smallest_weight = std::min(skin_.smallest_weight, in.weight);
      }
    }
    skin_.source_influences = std::max(skin_.source_influences, static_cast<int>(influences.size()));
    const bool off = std::abs(sum - 1.0) > 1e-3;
    if (influences.empty() || !(sum > 0.0)) {
      per_vertex_[j].assign(1, Influence{bone_count_, 1.0});  // stays at rest
      return off;
    }
    for (Influence& in : influences) in.weight /= sum;
    std::sort(influences.begin(), influences.end(), [](const Influence& a, const Influence& b) {
      return std::abs(a.weight) > std::abs(b.weight) || (std::abs(a.weight) == std::abs(b.weight) && a.bone < b.bone);
    });
    const Eigen::Vector3d v = V_.row(j).transpose();
    std::size_t keep = influences.size();
    while (keep > 1 && drop_bound(influences, keep - 1, v, tolerance_) <= tolerance_) --keep;
    if (keep > static_cast<std::size_t>(max_)) keep = static_cast<std::size_t>(max_);
    if (keep < influences.size())
      skin_.dropped_bound = std::max(skin_.dropped_bound, drop_bound(influences, keep, v, std::numeric_limits<double>::infinity()));
    influences.resize(keep);
    double kept = 0.0;
    for (const Influence& in : influences) kept += in.weight;
    for (Influence& in : influences) in.weight /= kept;
    per_vertex_[j] = std::move(influences);
    return off;
  }

  void pack() {
    std::size_t needed = 1;
    for (const auto& v : per_vertex_) needed = std::max(needed, v.size());
    skin_.kept_influences = static_cast<int>(needed);
    const int slots = compact_influence_stride(static_cast<int>(needed));
    skin_.influences = slots;
    std::vector<std::uint16_t> bones(per_vertex_.size() * slots, 0);
    skin_.weights.assign(per_vertex_.size() * slots, 0.0f);
    for (std::size_t j = 0; j < per_vertex_.size(); ++j)
      for (std::size_t k = 0; k < per_vertex_[j].size(); ++k) {
        bones[j * slots + k] = static_cast<std::uint16_t>(per_vertex_[j][k].bone);
        skin_.weights[j * slots + k] = static_cast<float>(per_vertex_[j][k].weight);
      }
    skin_.set_bones(std::move(bones));
  }

 private:
  // How far keeping only influences [0, keep) (renormalised) can move v; the
  // sum stops early once it passes stop_above (the answer is then "too far").
  double drop_bound(const std::vector<Influence>& influences, std::size_t keep, const Eigen::Vector3d& v,
                    double stop_above) const {
    double kept_sum = 0.0;
    for (std::size_t j = 0; j < keep; ++j) kept_sum += influences[j].weight;
    if (!(kept_sum > 0.0)) return std::numeric_limits<double>::infinity();
    double bound = 0.0;
    for (std::size_t k = keep; k < influences.size() && bound <= stop_above; ++k) {
      double spread = 0.0;
      for (std::size_t j = 0; j < keep; ++j)
        spread += std::abs(influences[j].weight) * bound_(influences[j].bone, influences[k].bone, v);
      bound += std::abs(influences[k].weight) * spread / kept_sum;
    }
    return bound;
  }

  PathBound bound_;
  const Eigen::MatrixXd& V_;
  int max_;
  int bone_count_;
  double tolerance_ = 0.0;
  CompactSkin& skin_;
  std::vector<std::vector<Influence>> per_vertex_;
};

}  // namespace

void CompactSkin::set_bones(std::vector<std::uint16_t> bones) {
  largest_bone_ = bones.empty() ? 0 : *std::max_element(bones.begin(), bones.end());
  bones_ = std::move(bones);
}

int compact_influence_stride(int needed) {
  for (const int stride : kStrides)
    if (stride >= needed) return stride;
  return kMaxInfluences;
}

int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& V, const Eigen::MatrixXd& W,
                       int max_influences, CompactSkin& skin) {
  assert(W.rows() == V.rows());
  Compactor compactor(skeleton, V, max_influences, skin);
  int renormalised = 0;
  std::vector<Influence> influences;
  for (Eigen::Index j = 0; j < W.rows(); ++j) {
    influences.clear();
    for (std::size_t i = 0; i < skeleton.size(); ++i) {
      const int column = skeleton[i].weight_index;
      if (column >= 0 && W(j, column) != 0.0) influences.push_back({static_cast<int>(i), W(j, column)});
    }
    renormalised += compactor.add(j, influences);
  }
  compactor.pack();
  return renormalised;
}

int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& V,
                       const std::vector<std::vector<int>>& vertex_bones,
                       const std::vector<std::vector<double>>& vertex_weights, int max_influences,
                       CompactSkin& skin) {
  assert(vertex_bones.size() == vertex_weights.size() && static_cast<Eigen::Index>(vertex_bones.size()) == V.rows());
  Compactor compactor(skeleton, V, max_influences, skin);
  int renormalised = 0;
  std::vector<Influence> influences;
  for (std::size_t j = 0; j < vertex_bones.size(); ++j) {
    influences.clear();
    for (std::size_t k = 0; k < vertex_bones[j].size(); ++k) {
      auto same = std::find_if(influences.begin(), influences.end(),
                               [&](const Influence& in) { return in.bone == vertex_bones[j][k]; });
      if (same != influences.end())
        same->weight += vertex_weights[j][k];
      else
        influences.push_back({vertex_bones[j][k], vertex_weights[j][k]});
    }
    influences.erase(std::remove_if(influences.begin(), influences.end(),
                                    [](const Influence& in) { return in.weight == 0.0; }),
                     influences.end());
    renormalised += compactor.add(static_cast<Eigen::Index>(j), influences);
  }
  compactor.pack();
  return renormalised;
}

}  // namespace kinema

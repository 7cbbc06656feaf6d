#include "kinema/runtime/compact_skin.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace kinema {

namespace {

struct Influence {
  int bone;
  double weight;
};

// Keeps the heaviest influences, drops negligible ones, renormalises.
// Returns true when the original sum was off 1 by more than 1e-3.
bool compact_vertex(std::vector<Influence>& influences, int max_influences, int bone_count) {
  double sum = 0.0;
  for (const Influence& in : influences) sum += in.weight;
  const bool off = std::abs(sum - 1.0) > 1e-3;
  std::sort(influences.begin(), influences.end(),
            [](const Influence& a, const Influence& b) { return a.weight > b.weight || (a.weight == b.weight && a.bone < b.bone); });
  if (influences.empty() || influences.front().weight <= 0.0) {
    influences.assign(1, Influence{bone_count, 1.0});  // stays at rest
    return off;
  }
  const double cutoff = influences.front().weight * kInfluencePruneThreshold;
  size_t keep = 0;
  while (keep < influences.size() && keep < static_cast<size_t>(max_influences) &&
         influences[keep].weight > cutoff)
    ++keep;
  influences.resize(keep);
  double kept = 0.0;
  for (const Influence& in : influences) kept += in.weight;
  for (Influence& in : influences) in.weight /= kept;
  return off;
}

void pack(const std::vector<std::vector<Influence>>& per_vertex, CompactSkin& skin) {
  size_t slots = 1;
  for (const auto& v : per_vertex) slots = std::max(slots, v.size());
  skin.influences = static_cast<int>(slots);
  skin.bones.assign(per_vertex.size() * slots, 0);
  skin.weights.assign(per_vertex.size() * slots, 0.0f);
  for (size_t j = 0; j < per_vertex.size(); ++j) {
    for (size_t k = 0; k < per_vertex[j].size(); ++k) {
      skin.bones[j * slots + k] = static_cast<std::uint16_t>(per_vertex[j][k].bone);
      skin.weights[j * slots + k] = static_cast<float>(per_vertex[j][k].weight);
    }
  }
}

}  // namespace

int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& W, int max_influences,
                       CompactSkin& skin) {
  assert(max_influences >= 1 && max_influences <= kMaxInfluences);
  const int bone_count = static_cast<int>(skeleton.size());
  std::vector<std::vector<Influence>> per_vertex(W.rows());
  int renormalised = 0;
  for (Eigen::Index j = 0; j < W.rows(); ++j) {
    for (int i = 0; i < bone_count; ++i) {
      const int column = skeleton[i].weight_index;
      if (column >= 0 && W(j, column) > 0.0) per_vertex[j].push_back({i, W(j, column)});
    }
    renormalised += compact_vertex(per_vertex[j], max_influences, bone_count);
  }
  pack(per_vertex, skin);
  return renormalised;
}

int build_compact_skin(int bone_count, const std::vector<std::vector<int>>& vertex_bones,
                       const std::vector<std::vector<double>>& vertex_weights, int max_influences,
                       CompactSkin& skin) {
  assert(max_influences >= 1 && max_influences <= kMaxInfluences);
  assert(vertex_bones.size() == vertex_weights.size());
  std::vector<std::vector<Influence>> per_vertex(vertex_bones.size());
  int renormalised = 0;
  for (size_t j = 0; j < vertex_bones.size(); ++j) {
    // A joint listed twice (legal in glTF) contributes the sum of its weights.
    for (size_t k = 0; k < vertex_bones[j].size(); ++k) {
      if (vertex_weights[j][k] <= 0.0) continue;
      auto same = std::find_if(per_vertex[j].begin(), per_vertex[j].end(),
                               [&](const Influence& in) { return in.bone == vertex_bones[j][k]; });
      if (same != per_vertex[j].end())
        same->weight += vertex_weights[j][k];
      else
        per_vertex[j].push_back({vertex_bones[j][k], vertex_weights[j][k]});
    }
    renormalised += compact_vertex(per_vertex[j], max_influences, bone_count);
  }
  pack(per_vertex, skin);
  return renormalised;
}

}  // namespace kinema

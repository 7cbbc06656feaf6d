#include "kinema/runtime/morph_job.h"

#include <algorithm>

#include "kinema/runtime/error.h"

namespace kinema {

CompactMorphs build_compact_morphs(const std::vector<MorphSet>& sets, std::size_t vertex_count) {
  CompactMorphs out;
  out.vertex_count = vertex_count;
  out.set_first_target.push_back(0);
  out.target_first.push_back(0);
  for (const MorphSet& set : sets) {
    for (const MorphTarget& target : set.targets) {
      for (std::size_t k = 0; k < target.vertices.size(); ++k) {
        out.vertices.push_back(static_cast<std::uint32_t>(target.vertices[k]));
        for (int c = 0; c < 3; ++c) {
          out.position_deltas.push_back(static_cast<float>(target.position_deltas(k, c)));
          out.normal_deltas.push_back(target.normal_deltas.rows() ? static_cast<float>(target.normal_deltas(k, c)) : 0.0f);
        }
      }
      out.target_first.push_back(static_cast<std::uint32_t>(out.vertices.size()));
    }
    out.set_first_target.push_back(static_cast<int>(out.target_first.size() - 1));
  }
  return out;
}

std::vector<float> flat_morph_weights(const MorphWeights& weights) {
  std::vector<float> flat;
  for (const std::vector<double>& set : weights)
    for (const double w : set) flat.push_back(static_cast<float>(w));
  return flat;
}

void MorphJob::Validate() const {
  const std::string job = "morph job";
  if (!morphs || !weights || !rest_positions || !positions) throw Error(job, "", "a required pointer is null");
  if (vertex_count == 0) throw Error(job, "", "no vertices");
  if (morphs->vertex_count != vertex_count)
    throw Error(job, "", "morphs were built for " + std::to_string(morphs->vertex_count) + " vertices, not " +
                             std::to_string(vertex_count));
  if (!rest_normals != !normals) throw Error(job, "", "normals need both rest_normals and an output");
}

void MorphJob::Run() const {
  Validate();
  std::copy_n(rest_positions, 3 * vertex_count, positions);
  if (normals) std::copy_n(rest_normals, 3 * vertex_count, normals);
  const std::size_t targets = morphs->target_count();
  for (std::size_t t = 0; t < targets; ++t) {
    const float w = weights[t];
    if (w == 0.0f) continue;
    const std::uint32_t begin = morphs->target_first[t], end = morphs->target_first[t + 1];
    const std::uint32_t* vertex = morphs->vertices.data();
    const float* dp = morphs->position_deltas.data();
    const float* dn = morphs->normal_deltas.data();
    if (normals) {
      for (std::uint32_t e = begin; e < end; ++e) {
        float* p = positions + 3 * std::size_t(vertex[e]);
        float* n = normals + 3 * std::size_t(vertex[e]);
        p[0] += w * dp[3 * e], p[1] += w * dp[3 * e + 1], p[2] += w * dp[3 * e + 2];
        n[0] += w * dn[3 * e], n[1] += w * dn[3 * e + 1], n[2] += w * dn[3 * e + 2];
      }
    } else {
      for (std::uint32_t e = begin; e < end; ++e) {
        float* p = positions + 3 * std::size_t(vertex[e]);
        p[0] += w * dp[3 * e], p[1] += w * dp[3 * e + 1], p[2] += w * dp[3 * e + 2];
      }
    }
  }
}

}  // namespace kinema

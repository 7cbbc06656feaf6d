#pragma once
// Per-vertex skinning influences in a compact, fixed-stride form shared by the
// fast CPU path (skin_job.h) and the GPU compute shader.
//
// Every vertex has `influences` slots (1..8). Slot k of vertex j is
// bones[j*influences + k], weights[j*influences + k]. Unused slots have weight
// 0 and bone 0. Each vertex's weights sum to 1 (renormalised on build).
// A vertex with no weight at all stays at its rest position: it gets one slot
// on the palette's trailing identity, bone index == #bones (the palette
// always has #bones + 1 entries, see bone_palette.h).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

constexpr int kMaxInfluences = 8;

// Weights below this fraction of a vertex's largest weight are dropped before
// renormalising: they move a vertex by less than 1e-4 of its bone's motion.
constexpr double kInfluencePruneThreshold = 1e-4;

struct CompactSkin {
  int influences = 0;                // slots per vertex, 1..kMaxInfluences
  std::vector<std::uint16_t> bones;  // #V·influences bone indices, ≤ #bones
  std::vector<float> weights;        // #V·influences weights in [0, 1]

  std::size_t vertex_count() const { return influences ? weights.size() / influences : 0; }
};

// Builds compact influences from the course's dense weights.
//
// Inputs:
//   skeleton        #bones bones; bone i reads column weight_index_i of W
//   W               #V×#weights dense weights (negative weights are a caller error)
//   max_influences  1..kMaxInfluences; the largest weights are kept
// Outputs:
//   skin            compact influences; slots = the most any vertex needs, ≤ max_influences
// Returns the number of vertices whose weight sum was off 1 by more than 1e-3.
int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& W, int max_influences,
                       CompactSkin& skin);

// Builds compact influences from per-vertex (bone, weight) lists, as glTF gives them.
//
// Inputs:
//   bone_count      #bones
//   vertex_bones    #V lists of bone indices in [0, #bones)
//   vertex_weights  #V lists of non-negative weights, same lengths
//   max_influences  1..kMaxInfluences
// Outputs:
//   skin            compact influences
// Returns the number of vertices whose weight sum was off 1 by more than 1e-3.
int build_compact_skin(int bone_count, const std::vector<std::vector<int>>& vertex_bones,
                       const std::vector<std::vector<double>>& vertex_weights, int max_influences,
                       CompactSkin& skin);

}  // namespace kinema

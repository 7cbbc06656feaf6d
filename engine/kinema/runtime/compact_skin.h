#pragma once
// Per-vertex skinning influences in a compact, fixed-stride form shared by the
// fast CPU path (skin_job.h) and the GPU compute shader.
//
// Every vertex has `influences` slots (1..kMaxInfluences, one of
// compact_influence_strides()), heaviest first (largest |w|). Unused slots have
// weight 0 and bone 0. Each vertex's weights sum to 1 (renormalised on build).
//
// Packed, because skinning a big mesh is bound by the bytes it reads:
//   - bone indices take one byte (bones8) when every index is below 256, else
//     two (bones16); exactly one of the two is filled. Slot k of vertex j is
//     entry j*influences + k.
//   - weights hold slots 1..influences−1 only, entry j*(influences−1) + k−1;
//     slot 0's weight is 1 minus their float sum (compact_first_weight). So a
//     4-influence vertex reads 16 bytes instead of 24, and the derived weight
//     keeps float precision: 16-bit weights would not (docs/precision.md).
//     Every reader (kernels, GPU shader, reference, export) derives it the
//     same way, so they all blend with the same weights. Weights may be negative
// (weight solvers such as bounded biharmonic weights leave small negatives;
// SPEC §1 takes them as they are). A vertex with no weight at all stays at its
// rest position: it gets one slot on the palette's trailing identity, bone
// index == #bones (the palette always has #bones + 1 entries, see
// bone_palette.h).
//
// Which weights are kept. Every non-zero weight is kept unless dropping it
// provably moves the vertex by less than kDropTolerance of the model size (the
// rest mesh's bounding-box diagonal), under any pose of the rig's joints:
// dropping the weights D of a vertex v and renormalising the kept ones K moves
// it by Σ_{k∈D} w_k (T_k v − c) with c the kept blend, and
// |T_k v − c| ≤ Σ_{j∈K} |w_j / Σ_K w| · |T_k v − T_j v|. T_j⁻¹T_k is the
// product of the local rotations of the bones on the tree path between j and
// k (below their common ancestor), each about its joint (rest_T's origin), and
// a rotation about a point c_i moves v by at most 2|v − c_i|, so
// |T_k v − T_j v| ≤ 2 Σ_{i on the path} |v − c_i|. That bound holds for every
// joint rotation (course rigs, xzx posing of glTF rigs); for a glTF clip that
// also translates or scales joints it is not a proof (tests measure such clips
// against a double-precision reference). The smallest |w| go first while
// the bound over all dropped weights stays within the tolerance. Only a vertex
// with more than max_influences weights left loses more, heaviest kept; the
// bound then says by how much (dropped_bound, reported by `kinema info`).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

constexpr int kMaxInfluences = 32;

// Weights may be dropped where they move a vertex by less than this fraction
// of the model size (float skinning itself is good to about 1e-7).
constexpr double kDropTolerance = 1e-7;

// The strides the fast kernels have a specialised loop for; a vertex count
// between two is padded up to the next (padding slots have weight 0).
int compact_influence_stride(int needed);

// Slot 0's weight of a vertex from its `stored` other weights: 1 − their sum,
// added in slot order (every reader adds them in this order).
inline float compact_first_weight(const float* others, int stored) {
  float sum = 0.0f;
  for (int k = 0; k < stored; ++k) sum += others[k];
  return 1.0f - sum;
}

struct CompactSkin {
  int influences = 0;                  // slots per vertex, 1..kMaxInfluences
  std::vector<std::uint8_t> bones8;    // #V·influences bone indices when all are < 256, else empty
  std::vector<std::uint16_t> bones16;  // #V·influences bone indices ≤ #bones otherwise, else empty
  std::vector<float> weights;          // #V·(influences − 1) weights of slots 1.., see above

  // What building it found in the source weights (kinema info).
  std::size_t negative_weights = 0;  // source weights below zero
  double smallest_weight = 0.0;      // the most negative source weight, 0 when none is
  int source_influences = 0;         // most non-zero source weights of one vertex
  int kept_influences = 0;           // most weights one vertex keeps (influences pads it)
  double dropped_bound = 0.0;        // bound on how far dropped weights move a vertex, model units
  double size = 0.0;                 // the rest mesh's bounding-box diagonal

  std::size_t slot_count() const { return bones8.size() + bones16.size(); }
  std::size_t vertex_count() const { return influences > 0 ? slot_count() / influences : 0; }
  bool wide_bones() const { return !bones16.empty(); }
  // Slot k of vertex j (no range checks; SkinJob::Validate() checks sizes).
  std::uint16_t bone(std::size_t j, int k) const {
    const std::size_t slot = j * influences + k;
    return wide_bones() ? bones16[slot] : bones8[slot];
  }
  float weight(std::size_t j, int k) const {
    const float* others = weights.data() + j * (influences - 1);
    return k == 0 ? compact_first_weight(others, influences - 1) : others[k - 1];
  }
};

// Packs per-slot arrays into a CompactSkin: indices in one byte when they all
// fit, slot 0's weight left to compact_first_weight.
//
// Inputs:
//   influences  slots per vertex, ≥ 1
//   bones       #V·influences bone indices
//   weights     #V·influences weights, each vertex's summing to 1 within 1e-4
//               (its slot 0 weight is not stored but derived from the others)
// Outputs:
//   skin        influences, bones8 or bones16, weights (the statistics untouched)
// Throws kinema::Error ("compact skin") on sizes that disagree or a vertex whose
// weights do not sum to 1 (deriving slot 0 would change its pose).
void pack_compact_skin(int influences, const std::vector<std::uint16_t>& bones, const std::vector<float>& weights,
                       CompactSkin& skin);

// Builds compact influences from the course's dense weights.
//
// Inputs:
//   skeleton        #bones bones; bone i reads column weight_index_i of W; rest_T
//                   origins and parents give the drop bound
//   V               #V×3 rest positions
//   W               #V×#weights dense weights, used as they are (negatives too)
//   max_influences  1..kMaxInfluences; beyond it the largest |w| are kept
// Outputs:
//   skin            compact influences; slots = the stride for the most any vertex keeps
// Returns the number of vertices whose weight sum was off 1 by more than 1e-3.
int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& V, const Eigen::MatrixXd& W,
                       int max_influences, CompactSkin& skin);

// Builds compact influences from per-vertex (bone, weight) lists, as glTF gives them.
//
// Inputs:
//   skeleton        #bones bones (rest_T origins and parents give the drop bound)
//   V               #V×3 rest positions
//   vertex_bones    #V lists of bone indices in [0, #bones); a bone listed twice
//                   contributes the sum of its weights
//   vertex_weights  #V lists of weights, same lengths
//   max_influences  1..kMaxInfluences
// Outputs:
//   skin            compact influences
// Returns the number of vertices whose weight sum was off 1 by more than 1e-3.
int build_compact_skin(const Skeleton& skeleton, const Eigen::MatrixXd& V,
                       const std::vector<std::vector<int>>& vertex_bones,
                       const std::vector<std::vector<double>>& vertex_weights, int max_influences,
                       CompactSkin& skin);

}  // namespace kinema

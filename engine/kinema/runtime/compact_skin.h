#pragma once
// Per-vertex skinning influences in a compact, fixed-stride form shared by the
// fast CPU path (skin_job.h) and the GPU compute shader.
//
// Every vertex has `influences` slots (1..kMaxInfluences, one of
// compact_influence_strides()). Slot k of vertex j is bones()[j*influences + k],
// weights[j*influences + k]. Unused slots have weight 0 and bone 0. Each
// vertex's weights sum to 1 (renormalised on build). Weights may be negative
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

struct CompactSkin {
  int influences = 0;          // slots per vertex, 1..kMaxInfluences
  std::vector<float> weights;  // #V·influences weights, each vertex's summing to 1

  // #V·influences bone indices, ≤ #bones. They are set as a whole so that the
  // largest is known: SkinJob then checks them against the palette without
  // reading them on every run (a scan of the indices was 5–7 % of a
  // two-thread run, docs/benchmarks.md).
  const std::vector<std::uint16_t>& bones() const { return bones_; }
  void set_bones(std::vector<std::uint16_t> bones);
  std::uint16_t largest_bone() const { return largest_bone_; }  // 0 when there are none

  // What building it found in the source weights (kinema info).
  std::size_t negative_weights = 0;  // source weights below zero
  double smallest_weight = 0.0;      // the most negative source weight, 0 when none is
  int source_influences = 0;         // most non-zero source weights of one vertex
  int kept_influences = 0;           // most weights one vertex keeps (influences pads it)
  double dropped_bound = 0.0;        // bound on how far dropped weights move a vertex, model units
  double size = 0.0;                 // the rest mesh's bounding-box diagonal

  std::size_t vertex_count() const { return influences ? weights.size() / influences : 0; }

 private:
  std::vector<std::uint16_t> bones_;
  std::uint16_t largest_bone_ = 0;
};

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

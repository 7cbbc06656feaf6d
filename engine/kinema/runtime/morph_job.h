#pragma once
// Fast morphing of a rest mesh in single precision, ahead of SkinJob: the
// editor's and the benchmarks' path; morph_mesh() (morph_targets.h) is the
// double-precision reference it is tested against.
//
// CompactMorphs holds every target of every set one after another, each as
// its vertex indices and float deltas, so a run copies the rest mesh and adds
// w·Δ only where a target with a non-zero weight moves a vertex: its cost is
// that of the non-zero deltas, whatever the mesh size. Normals get their
// deltas without being made unit again: both skinning methods normalise
// their output normals, and a scale does not change the skinned direction.
//
// Validate() rejects, with a kinema::Error naming the rule:
//   - a null morphs, weights, rest_positions or positions pointer
//   - morphs built for another vertex count than vertex_count, or zero vertices
//   - normals requested (rest_normals set) without an output, or the reverse
// Run() validates first and writes nothing when invalid.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kinema/runtime/morph_targets.h"

namespace kinema {

struct CompactMorphs {
  std::size_t vertex_count = 0;
  std::vector<int> set_first_target;         // #sets + 1: set s owns targets [set_first_target[s], [s+1])
  std::vector<std::uint32_t> target_first;   // #targets + 1: target t owns entries [target_first[t], [t+1])
  std::vector<std::uint32_t> vertices;       // per entry, the vertex it moves
  std::vector<float> position_deltas;        // per entry, 3
  std::vector<float> normal_deltas;          // per entry, 3 (0 where the target has no normal deltas)

  std::size_t target_count() const { return target_first.empty() ? 0 : target_first.size() - 1; }
};

// Packs validated sets (validate_morphs) for a mesh of vertex_count vertices.
CompactMorphs build_compact_morphs(const std::vector<MorphSet>& sets, std::size_t vertex_count);

// One weight per target, set after set, as MorphJob and the GPU read them.
std::vector<float> flat_morph_weights(const MorphWeights& weights);

struct MorphJob {
  // Inputs
  const CompactMorphs* morphs = nullptr;
  const float* weights = nullptr;         // morphs->target_count() weights
  const float* rest_positions = nullptr;  // #V·3
  const float* rest_normals = nullptr;    // #V·3, or null for positions only
  std::size_t vertex_count = 0;

  // Outputs
  float* positions = nullptr;  // #V·3 morphed positions, rest space
  float* normals = nullptr;    // #V·3 morphed normals (not unit), when rest_normals is set

  void Validate() const;
  void Run() const;
};

}  // namespace kinema

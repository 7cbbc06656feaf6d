#pragma once
// Morph targets (blend shapes; glTF 2.0 §3.7.2.2): a mesh's targets each move
// some of its vertices by a delta, and a morphed vertex is
//   p + Σ_i w_i · Δp_i   (normals likewise: n + Σ_i w_i · Δn_i, made unit)
// in rest (bind) space, before skinning, so the skin then moves the morphed
// mesh. Targets are stored sparsely: only the vertices a target moves, so a
// face with 50 targets costs what its non-zero deltas cost.
//
// Weights come from a clip's morph channel (clip.h), else the set's default
// weights (glTF node.weights, else mesh.weights, else 0), and the command
// line's --morph overrides them on top (SPEC §4).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinema/runtime/transform_animation.h"

namespace kinema {

struct MorphTarget {
  std::string name;               // mesh.extras.targetNames[i], else "target<i>"
  std::vector<int> vertices;      // model vertex indices the target moves, strictly increasing
  Eigen::MatrixXd position_deltas;  // #vertices×3, rest space
  Eigen::MatrixXd normal_deltas;    // #vertices×3, or 0 rows when the file gives none
};

// The targets of one mesh instance (a glTF node with a mesh that has targets).
struct MorphSet {
  std::string name;       // the mesh's name, else its node's, else "mesh<i>"
  int node = -1;          // the glTF node, -1 when not from glTF
  int first_vertex = 0, vertex_count = 0;  // the model vertices of that node's mesh
  std::vector<MorphTarget> targets;
  std::vector<double> default_weights;  // #targets
};

// Per set, per target: the weight of each target (#sets lists of #targets).
using MorphWeights = std::vector<std::vector<double>>;

// An animation of one set's weights, as a glTF "weights" channel stores it.
struct MorphChannel {
  int set = -1;  // index into Model::morphs
  int targets = 0;
  TransformChannel::Sampler sampler = TransformChannel::Sampler::Linear;
  std::vector<double> times;   // strictly increasing, seconds
  // #times·targets values, key by key; CUBICSPLINE stores (in-tangents,
  // values, out-tangents) per key, each `targets` long, as glTF does.
  std::vector<double> values;
};

// Every set's default weights.
MorphWeights default_morph_weights(const std::vector<MorphSet>& sets);

// A channel's weights at time t (clamped to its keys), per glTF: STEP holds
// the previous key, LINEAR interpolates, CUBICSPLINE is the Hermite spline of
// glTF Appendix C with tangents scaled by the key interval.
//
// Outputs:
//   weights  channel.targets values
void sample_morph_channel(const MorphChannel& channel, double t, double* weights);

// Checks sets and weights against a mesh of #V vertices. Throws
// kinema::Error(source, place, problem) for: a set whose vertex range leaves
// the mesh, a target vertex outside its set's range or not increasing, deltas
// whose rows differ from the target's vertices or that are not finite,
// default weights not one per target or not finite; and, when weights is not
// null, weights that are not one list per set of one per target or not finite.
void validate_morphs(const std::string& source, const std::vector<MorphSet>& sets, Eigen::Index vertex_count,
                     const MorphWeights* weights);

// The morphed rest mesh in double precision (the reference every fast path is
// checked against).
//
// Inputs:
//   sets     validated morph sets
//   weights  one list per set, one weight per target
//   V, N     #V×3 rest positions and unit normals (N may have 0 rows)
// Outputs:
//   MV, MN   #V×3 morphed positions, and normals made unit again (MN has N's rows)
void morph_mesh(const std::vector<MorphSet>& sets, const MorphWeights& weights, const Eigen::MatrixXd& V,
                const Eigen::MatrixXd& N, Eigen::MatrixXd& MV, Eigen::MatrixXd& MN);

// The largest |Δp| of a target, model units.
double largest_delta(const MorphTarget& target);

}  // namespace kinema

#pragma once
// The pose of a model at a time of one of its clips.
//
// Inputs:
//   model  a loaded model
//   clip   index into model.clips, or -1 for none (the skeleton's own angles)
//   t      seconds; each track clamps to its own keys
// Outputs:
//   posed  the skeleton with the clip's motion and the angles of its tracked
//          bones (see apply_clip)
//   T      #bones pose transforms, rest space -> pose space
#include "kinema/runtime/model.h"

namespace kinema {

void pose_at(const Model& model, int clip, double t, Skeleton& posed, Transforms& T);

// The morph weights of a model at a time of one of its clips: each set's
// default weights, and the clip's channels where it animates a set
// (clip -1: the defaults alone).
MorphWeights morph_weights_at(const Model& model, int clip, double t);

}  // namespace kinema

#pragma once
// Turning a glTF clip (transforms played back exactly) into editable keys of
// xzx angles, and the angle decomposition it rests on.
//
// The course model can only rotate a bone about its own joint, so baking keeps
// each bone's rotation relative to its parent and drops any translation or
// scale the clip animates; the baked keys replay the clip exactly when it
// only rotates joints, as most skinned clips do.
#include <vector>

#include "kinema/runtime/keyframes.h"
#include "kinema/runtime/model.h"

namespace kinema::editor {

// Angles (θ1, θ2, θ3) in degrees with Rx(θ3) · Rz(θ2) · Rx(θ1) = R, choosing
// among the equivalent triples (θ2 ↔ −θ2, multiples of 360°) the one nearest
// to `near`, so consecutive keys do not jump.
//
// Inputs:
//   R     3×3 rotation matrix
//   near  angles to stay close to, degrees
Eigen::Vector3d rotation_to_xzx(const Eigen::Matrix3d& R, const Eigen::Vector3d& near);

// Keys for every bone of `rig` sampled from clip `clip` (a glTF clip) at
// `rate` samples per second from its start to its end, shifted to start at 0,
// linear interpolation.
//
// Outputs:
//   returns  one track per bone, keys at times in [0, duration]
std::vector<Track> bake_clip(const Model& rig, int clip, double rate);

}  // namespace kinema::editor

#pragma once
// Motion paths: where chosen bones' tips go over the current clip, sampled
// exactly as the document shows them (animate_skeleton_at, then forward
// kinematics once per frame for all bones), for the viewport to draw.
//
// Inputs:
//   doc    a document; its current clip is sampled
//   bones  #b bone indices, each in [0, #bones)
//   rate   samples per second, > 0 (the timeline's frame rate)
// Outputs:
//   paths  #b paths, in the order of `bones`: points[k] is the bone's tip
//          T_i·rest_T_i·(length_i, 0, 0) at t_k = min(k / rate, length),
//          k = 0..frames with frames = ⌈length·rate⌉ (so frames + 1 points,
//          the last one at the clip's end); keyed[k] is 1 where a key of the
//          bone's own track lies nearest to t_k (keys snap to frames in the
//          editor, so that is the key's own time there)
// Throws kinema::Error("motion paths", ...) for a bone out of range or a rate
// that is not positive and finite.
#include <Eigen/Core>
#include <vector>

#include "kinema/document/document.h"

namespace kinema {

struct MotionPath {
  int bone = -1;
  std::vector<Eigen::Vector3d> points;
  std::vector<char> keyed;  // one per point
};

void motion_paths(const Document& doc, const std::vector<int>& bones, double rate, std::vector<MotionPath>& paths);

// The sample count's frames: ⌈length·rate⌉, with a length that is a whole
// number of frames up to rounding (1e-9 frames) not gaining a frame.
int path_frames(double length, double rate);

}  // namespace kinema

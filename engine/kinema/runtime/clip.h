#pragma once
// A named animation clip: keyframe tracks of xzx angles (course rigs, the
// editor's keys), a glTF transform animation played back exactly, or both:
// then the clip's motion drives every bone (Bone::motion) and the tracks'
// angles turn bones on top of it, so editing a glTF clip keeps every channel
// it has exact wherever the user did not change it (SPEC §4).
#include <memory>
#include <string>
#include <vector>

#include "kinema/runtime/keyframes.h"
#include "kinema/runtime/transform_animation.h"

namespace kinema {

struct Clip {
  std::string name;
  std::vector<Track> tracks;                             // at most one per bone
  std::shared_ptr<const TransformAnimation> transforms;  // set for glTF clips
  double length = 0.0;  // seconds the clip plays, from 0 (authored clips); 0: the span of its keys

  // Time range the clip plays: [0, length] when it has a length, else the
  // span of its keys and channels (0, 0 for none).
  double start() const;
  double end() const;
  double duration() const { return end() - start(); }
};

// The clip's pose at time t on a skeleton: every bone's motion from the
// transform animation (identity without one), and the angles of each tracked
// bone from its track; untracked bones keep their angles (SPEC §2).
//
// Inputs:
//   clip      a clip whose tracks and animation fit the skeleton
//   t         seconds; each track and channel clamps to its own keys
// Outputs:
//   skeleton  motion and angles set; forward_kinematics then gives the pose
void apply_clip(const Clip& clip, double t, Skeleton& skeleton);

}  // namespace kinema

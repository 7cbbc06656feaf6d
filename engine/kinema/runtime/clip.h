#pragma once
// A named animation clip: keyframe tracks of xzx angles (course rigs, the
// editor's keys), a glTF transform animation played back exactly, or both:
// then the clip's motion drives every bone (Bone::motion) and the tracks'
// angles turn bones on top of it, so editing a glTF clip keeps every channel
// it has exact wherever the user did not change it (SPEC §4). Translation
// tracks move bones' joints (a retargeted clip's root motion).
#include <memory>
#include <string>
#include <vector>

#include "kinema/runtime/keyframes.h"
#include "kinema/runtime/morph_targets.h"
#include "kinema/runtime/transform_animation.h"

namespace kinema {

struct Clip {
  std::string name;
  std::vector<Track> tracks;                             // at most one per bone
  std::shared_ptr<const TransformAnimation> transforms;  // set for glTF clips
  double length = 0.0;  // seconds the clip plays, from 0 (authored clips); 0: the span of its keys
  std::vector<MorphChannel> morph_channels;  // glTF "weights" channels, at most one per morph set
  std::vector<MorphTrack> morph_tracks = {};  // the editor's morph keys, at most one per (set, target)
  // At most one per bone: keys hold the offset of the bone's joint in model
  // units, as its parent sees it (rest space, before the parent's pose), and
  // move the joint on top of the transform animation's motion.
  std::vector<Track> translation_tracks = {};

  // Time range the clip plays: [0, length] when it has a length, else the
  // span of its keys and channels (morph channels and tracks too) (0, 0 for none).
  double start() const;
  double end() const;
  double duration() const { return end() - start(); }
};

// The clip's pose at time t on a skeleton: every bone's motion from the
// transform animation (identity without one), translated by the bone's
// translation track where it has one, and the angles of each tracked bone
// from its track; untracked bones keep their angles (SPEC §2).
//
// Inputs:
//   clip      a clip whose tracks and animation fit the skeleton
//   t         seconds; each track and channel clamps to its own keys
// Outputs:
//   skeleton  motion and angles set; forward_kinematics then gives the pose
void apply_clip(const Clip& clip, double t, Skeleton& skeleton);

// The clip's morph weights at time t: each set its channel animates takes the
// channel's weights, then each target a morph track keys takes the track's
// weight (keys win over the glTF channel they were made on); the others keep
// theirs.
//
// Inputs:
//   clip     a clip whose channels and tracks fit the weights (one list per set)
//   t        seconds; each channel and track clamps to its own keys
// Outputs:
//   weights  the animated weights overwritten
void apply_clip_morphs(const Clip& clip, double t, MorphWeights& weights);

}  // namespace kinema

#pragma once
// A named animation clip: either keyframe tracks of xzx angles (course rigs,
// the editor's own keys) or a glTF transform animation played back exactly.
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

  // Time range the clip's keys span (0, 0 for no keys).
  double start() const;
  double end() const;
  double duration() const { return end() - start(); }
};

}  // namespace kinema

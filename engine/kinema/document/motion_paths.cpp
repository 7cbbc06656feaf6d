#include "kinema/document/motion_paths.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

int path_frames(double length, double rate) {
  return std::max(0, static_cast<int>(std::ceil(length * rate - 1e-9)));
}

void motion_paths(const Document& doc, const std::vector<int>& bones, double rate, std::vector<MotionPath>& paths) {
  if (!(rate > 0) || !std::isfinite(rate))
    throw Error("motion paths", "rate", "must be a positive number of samples per second, got " + std::to_string(rate));
  const int bone_count = static_cast<int>(doc.state.skeleton.size());
  for (int b : bones)
    if (b < 0 || b >= bone_count)
      throw Error("motion paths", "bones", "bone " + std::to_string(b) + " outside [0, " + std::to_string(bone_count) + ")");
  const double length = timeline_length(doc);
  const int frames = path_frames(length, rate);
  paths.assign(bones.size(), {});
  for (std::size_t p = 0; p < bones.size(); ++p) {
    paths[p].bone = bones[p];
    paths[p].points.resize(frames + 1);
    paths[p].keyed.assign(frames + 1, 0);
    if (const Track* track = find_track(doc.state, bones[p]))
      for (const Keyframe& key : track->keys) {
        const long k = std::lround(key.first * rate);
        if (k >= 0 && k <= frames) paths[p].keyed[k] = 1;
      }
  }
  // The clip is built once; each frame animates and poses every bone once.
  const Clip clip = engine_clip(doc, doc.state.current);
  Skeleton skeleton;
  Transforms T;
  for (int k = 0; k <= frames; ++k) {
    animate_skeleton_at(doc, clip, std::min(k / rate, length), skeleton);
    forward_kinematics(skeleton, T);
    for (MotionPath& path : paths) {
      const Bone& bone = skeleton[path.bone];
      path.points[k] = T[path.bone] * (bone.rest_T * Eigen::Vector3d(bone.length, 0, 0));
    }
  }
}

}  // namespace kinema

#include "kinema/runtime/pose_at.h"

#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

void pose_at(const Model& model, int clip, double t, Skeleton& posed, Transforms& T) {
  posed = model.skeleton;
  if (clip >= 0 && model.clips[clip].transforms) {
    sample_transform_animation(*model.clips[clip].transforms, t, T);
    return;
  }
  if (clip >= 0)
    for (const Track& track : model.clips[clip].tracks)
      if (!track.keys.empty()) posed[track.bone].xzx = sample_track(track, t);
  forward_kinematics(posed, T);
}

}  // namespace kinema

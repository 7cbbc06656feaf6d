#include "kinema/runtime/pose_at.h"

#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

void pose_at(const Model& model, int clip, double t, Skeleton& posed, Transforms& T) {
  posed = model.skeleton;
  if (clip >= 0) apply_clip(model.clips[clip], t, posed);
  forward_kinematics(posed, T);
}

}  // namespace kinema

#include "kinema/runtime/pose_at.h"

#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

void pose_at(const Model& model, int clip, double t, Skeleton& posed, Transforms& T) {
  posed = model.skeleton;
  if (clip >= 0) apply_clip(model.clips[clip], t, posed);
  forward_kinematics(posed, T);
}

MorphWeights morph_weights_at(const Model& model, int clip, double t) {
  MorphWeights weights = default_morph_weights(model.morphs);
  if (clip >= 0) apply_clip_morphs(model.clips[clip], t, weights);
  return weights;
}

}  // namespace kinema

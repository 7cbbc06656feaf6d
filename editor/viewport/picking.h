#pragma once
// CPU picking in the viewport: which bone a ray through the mouse hits.
//
// Each bone is treated as a capsule from its tail to its tip with a radius of
// a tenth of its length (the drawn octahedron's waist), the shape the user sees.
//
// Inputs:
//   skeleton  #bones bones (rest frames, lengths)
//   T         #bones pose transforms
//   origin, direction  the ray (direction unit length)
// Outputs:
//   returns   the hit bone nearest along the ray, or -1
#include <Eigen/Core>

#include "kinema/runtime/bone.h"

namespace kinema::editor {

int pick_bone(const Skeleton& skeleton, const Transforms& T, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction);

// Tail and tip of a bone in pose space.
void bone_segment(const Bone& bone, const Eigen::Affine3d& T, Eigen::Vector3d& tail, Eigen::Vector3d& tip);

}  // namespace kinema::editor

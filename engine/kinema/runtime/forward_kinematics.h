#pragma once
// Pose transforms of every bone, parents before children whatever the order
// of the list (SPEC §1): T_i = T_parent(i) · rest_T_i · R(xzx_i) · rest_T_i⁻¹.
//
// Inputs:
//   skeleton  #bones list of bones with rest frames and pose angles
// Outputs:
//   T         #bones list of rigid maps from rest space to pose space
// Throws kinema::Error on a parent cycle or an out-of-range parent.
#include "kinema/runtime/bone.h"

namespace kinema {

void forward_kinematics(const Skeleton& skeleton, Transforms& T);

}  // namespace kinema

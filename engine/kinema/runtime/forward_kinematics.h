#pragma once
// Pose transforms of every bone, parents before children whatever the order
// of the list (SPEC §1): T_i = T_parent(i) · motion_i · rest_T_i · R(xzx_i) · rest_T_i⁻¹,
// where motion_i is a glTF clip's own motion of the bone (identity otherwise).
//
// Inputs:
//   skeleton  #bones list of bones with rest frames and pose angles
// Outputs:
//   T         #bones list of maps from rest space to pose space (rigid unless a
//             glTF clip scales)
// Throws kinema::Error on a parent cycle or an out-of-range parent.
#include "kinema/runtime/bone.h"

namespace kinema {

void forward_kinematics(const Skeleton& skeleton, Transforms& T);

}  // namespace kinema

#pragma once
// The bone on the other side of a symmetric rig, by name, as Blender pairs
// them for X-mirror and symmetrise: a side marker L/R (any case) after or
// before a separator (. _ - or space) at either end of the name ("arm.L",
// "arm_r", "L_arm"), or the words Left/Right (any case) anywhere ("LeftArm",
// "b_Right_Leg"), swapped; a copy's number after a dot ("hand.L.001")
// stays at the end.
//
// mirrored_name  the name with its side swapped; the name itself when it has
//                no side (a bone on the symmetry plane: a spine, a head)
// mirrored_bone  the index of the bone so named in the skeleton, or `bone`
//                itself when the name has no side or no bone has the other
// side_of        the side the name has, Side::None on the plane
#include <string>

#include "kinema/runtime/bone.h"

namespace kinema {

enum class Side { None, Left, Right };

std::string mirrored_name(const std::string& name);
Side side_of(const std::string& name);
int mirrored_bone(const Skeleton& skeleton, int bone);

}  // namespace kinema

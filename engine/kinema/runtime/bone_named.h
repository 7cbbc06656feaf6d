#pragma once
// A bone by its name.
//
// Inputs:
//   skeleton  #bones list of bones
//   name      a bone's name
// Outputs:
//   returns   the index of the first bone so named, -1 when none is
#include <string>

#include "kinema/runtime/bone.h"

namespace kinema {

int bone_named(const Skeleton& skeleton, const std::string& name);

}  // namespace kinema

#pragma once
// An order of the bones in which every parent comes before its children.
//
// Inputs:
//   skeleton  #bones list of bones
// Outputs:
//   returns   #bones bone indices, parents first
// Throws kinema::Error (file "skeleton") on a parent index out of range or a
// parent cycle, naming the bone.
#include "kinema/runtime/bone.h"

namespace kinema {

std::vector<int> parents_first_order(const Skeleton& skeleton);

}  // namespace kinema

#pragma once
// Loads a course rig (SPEC §6): the .json description, its .ply mesh (ASCII or
// binary, any property order) and its .dmat weights, all from the json's folder.
//
// Inputs:
//   path  the .json file
// Outputs:
//   returns  the model: skeleton (bones named "bone<i>"), V, F, N, dense W,
//            compact skin, one clip "fk_animation" when the file has keys,
//            IK effectors (ik_constraints, else the last bone)
// Throws kinema::Error for every malformed input, naming the file and place.
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

Model load_course_rig(const std::string& path);

}  // namespace kinema

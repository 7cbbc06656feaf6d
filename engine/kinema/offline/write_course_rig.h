#pragma once
// Writes a model as a course rig (SPEC §6), the files load_course_rig reads
// back: PATH (the .json), and beside it PATH's stem with .ply (binary little
// endian, double positions) and .dmat (ASCII, 17 significant digits).
//
// Inputs:
//   model  a rig with dense weights W (#V×#columns; bind_rig.h makes them),
//          each bone's weight_index a column of W or -1
//   path   the .json to write
// Outputs:
//   the three files, each written whole (temporary file + rename), the json
//   last, so that it never names a mesh or weights that are not there
//   returns  what the course format cannot hold, one line each: clips past
//            the first, a clip's transform animation or morph channels (the
//            first clip's angle tracks are its fk_animation), and materials,
//            UVs and textures (a course rig is drawn as clay)
// Bone names, angles and limits are written (an infinite limit as ±1e10, as
// the course files write it), and the IK effectors as ik_constraints.
// Throws kinema::Error naming the file when a write fails or W does not fit.
#include <string>
#include <vector>

#include "kinema/runtime/model.h"

namespace kinema {

std::vector<std::string> write_course_rig(const Model& model, const std::string& path);

}  // namespace kinema

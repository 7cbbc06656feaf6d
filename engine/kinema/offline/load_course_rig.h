#pragma once
// Loads a course rig (SPEC §6): the .json description, its .ply mesh (ASCII or
// binary, any property order; read_ply.h) and its .dmat weights (read_dmat.h),
// both named relative to the json and kept inside its folder.
//
// Inputs:
//   path  the .json file
// Outputs:
//   returns  the model: skeleton in file order (names from an optional "name",
//            else "bone<i>"; angles from an optional "xzx", else zero; limits
//            kept as given, ±1e10 included), V, F, N, dense W (#V×#columns),
//            compact skin, one clip "fk_animation" when some track has keys
//            (keys sorted by time; an optional per-track "interpolation" of
//            catmull-rom, linear or step), IK effectors (ik_constraints, an
//            index or a list; the last bone when the field is absent)
// Throws kinema::Error naming the file and place for every malformed input: bad
// JSON (with its line and column), no bones or more than 65534, a missing field
// or one of the wrong type, non-finite numbers, a negative length, a rest_T
// that is not rigid (rotation orthonormal with determinant +1 within 1e-6, last
// row 0 0 0 1), xzx_min above xzx_max, initial angles outside the limits, a
// parent cycle or an out-of-range parent, a weight_id below -1 or past the
// weights' columns, weights whose row count is not the vertex count, a track
// for a missing bone, two tracks for one bone, two keys at one time, an
// ik_constraints bone out of range or listed twice, a file reference that is
// absolute or leaves the folder, and every rejection of read_ply and read_dmat.
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

Model load_course_rig(const std::string& path);

}  // namespace kinema

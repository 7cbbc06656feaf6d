#pragma once
// The bone palette that skinning reads, on the CPU fast path and the GPU alike.
//
// Inputs:
//   T        #bones pose transforms
// Outputs:
//   palette  (#bones + 1)·12 floats: for each bone the top three rows of its 4×4
//            matrix, row-major (std430-friendly: three vec4 rows); the last
//            entry is the identity, used by vertices with no weights.
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

void bone_palette(const Transforms& T, std::vector<float>& palette);

}  // namespace kinema

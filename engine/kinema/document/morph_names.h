#pragma once
// A morph set or target named the way `kinema pose --morph MESH:TARGET=W`
// names them: by its name first, else by its index written in decimal.
//
// Inputs:
//   sets  the rig's morph sets (Model::morphs)
//   text  a name, or an index such as "0"
// Outputs:
//   returns  the index of the set (of the target within set `set`), or -1
//            when nothing has that name or number
#include <string>
#include <vector>

#include "kinema/runtime/morph_targets.h"

namespace kinema {

int morph_set_index(const std::vector<MorphSet>& sets, const std::string& text);
int morph_target_index(const MorphSet& set, const std::string& text);

}  // namespace kinema

#include "kinema/runtime/bone_named.h"

namespace kinema {

int bone_named(const Skeleton& skeleton, const std::string& name) {
  for (std::size_t b = 0; b < skeleton.size(); ++b)
    if (skeleton[b].name == name) return static_cast<int>(b);
  return -1;
}

}  // namespace kinema

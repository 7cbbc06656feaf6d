#include "kinema/runtime/bone_palette.h"

namespace kinema {

void bone_palette(const Transforms& T, std::vector<float>& palette) {
  palette.resize((T.size() + 1) * 12);
  for (size_t i = 0; i <= T.size(); ++i) {
    const Eigen::Matrix4d M = i < T.size() ? T[i].matrix() : Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) palette[i * 12 + r * 4 + c] = static_cast<float>(M(r, c));
  }
}

}  // namespace kinema

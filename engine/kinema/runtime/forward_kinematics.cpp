#include "kinema/runtime/forward_kinematics.h"

#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/parents_first_order.h"

namespace kinema {

void forward_kinematics(const Skeleton& skeleton, Transforms& T) {
  T.resize(skeleton.size());
  for (const int i : parents_first_order(skeleton)) {
    const Bone& bone = skeleton[i];
    // rest_T is rigid, so its inverse is the transposed rotation.
    const Eigen::Affine3d local =
        bone.rest_T * euler_angles_to_transform(bone.xzx) * bone.rest_T.inverse(Eigen::Isometry);
    // Multiplying by an identity motion is exact, so course rigs get SPEC §1's bits.
    T[i] = (bone.parent < 0 ? bone.motion : T[bone.parent] * bone.motion) * local;
  }
}

}  // namespace kinema

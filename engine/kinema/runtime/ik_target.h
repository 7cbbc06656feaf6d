#pragma once
// An IK target as documents store it: a goal for one bone's tip (and
// optionally its frame, a pole for its chain, a chain length and weights) that
// the editor drags and `kinema ik` can start from. Model carries the targets a
// Kinema document or a Kinema-exported glTF file saved.
#include <Eigen/Core>

namespace kinema {

struct IkTarget {
  int bone = -1;                                       // bone whose tip is pulled
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // pose space
  bool pinned = false;  // pinned targets hold their bone while another is dragged
  // What IkJob adds to a tip position (ik_job.h); the defaults add nothing.
  bool oriented = false;                                      // also turn the bone's frame T_b · rest_T_b
  Eigen::Vector4d orientation = Eigen::Vector4d(1, 0, 0, 0);  // to this unit quaternion w, x, y, z
  bool has_pole = false;                                      // bend the chain towards the pole
  Eigen::Vector3d pole = Eigen::Vector3d::Zero();             // pose space
  int chain = 0;                // bones the target moves: the bone and chain − 1 ancestors; 0: every ancestor
  double position_weight = 1.0;  // ≥ 0
  double rotation_weight = 1.0;  // ≥ 0, used when oriented
};

}  // namespace kinema

#pragma once
// An IK target as documents store it: a goal for one bone's tip that the
// editor drags and `kinema ik` can start from. Model carries the targets a
// Kinema document or a Kinema-exported glTF file saved.
#include <Eigen/Core>

namespace kinema {

struct IkTarget {
  int bone = -1;                                       // bone whose tip is pulled
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // pose space
  bool pinned = false;  // pinned targets hold their bone while another is dragged
};

}  // namespace kinema

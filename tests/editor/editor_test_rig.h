#pragma once
// A small hand-made rig for the editor's window-free tests: a chain of three
// unit bones along +x (tails at x = 0, 1, 2), one vertex at each tip, no file.
#include <memory>

#include "kinema/runtime/model.h"

namespace kinema_test {

inline std::shared_ptr<const kinema::Model> chain_rig() {
  auto model = std::make_shared<kinema::Model>();
  model->path = "chain.json";
  model->format = "course";
  for (int i = 0; i < 3; ++i) {
    kinema::Bone bone;
    bone.name = "bone" + std::to_string(i);
    bone.parent = i - 1;
    bone.weight_index = i;
    bone.length = 1.0;
    bone.rest_T = Eigen::Translation3d(i, 0, 0) * Eigen::Affine3d::Identity();
    model->skeleton.push_back(bone);
  }
  model->V = Eigen::MatrixXd::Zero(3, 3);
  model->V.col(0) << 1, 2, 3;
  model->F = Eigen::MatrixXi::Zero(1, 3);
  model->F << 0, 1, 2;
  return model;
}

}  // namespace kinema_test

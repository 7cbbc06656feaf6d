#pragma once
// The length of the diagonal of points' axis-aligned bounding box: the
// "size of the model" that tolerances are relative to.
//
// Inputs:
//   V  #V by 3 points
// Outputs:
//   returns  the diagonal's length, 0 for no points
#include <Eigen/Core>

namespace kinema {

double bounding_box_diagonal(const Eigen::MatrixXd& V);

}  // namespace kinema

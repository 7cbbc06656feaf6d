#pragma once
// Unit vertex normals: the area-weighted sum of the adjacent faces' normals.
//
// Inputs:
//   V  #V×3 positions
//   F  #F×3 triangles (counter-clockwise seen from outside)
// Outputs:
//   N  #V×3 unit normals; a vertex on no (non-degenerate) face gets (0, 0, 1)
#include <Eigen/Core>

namespace kinema {

void per_vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXd& N);

}  // namespace kinema

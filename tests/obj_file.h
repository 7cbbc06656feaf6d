#pragma once
// Reading back the OBJ meshes `kinema pose` writes: the "v x y z" lines.
#include <Eigen/Core>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace kinema_test {

// #V×3 vertex positions in file order (empty for a missing file).
inline Eigen::MatrixXd obj_vertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> values;
  for (std::string line; std::getline(in, line);) {
    double x, y, z;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) values.insert(values.end(), {x, y, z});
  }
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(values.size() / 3), 3);
}

}  // namespace kinema_test

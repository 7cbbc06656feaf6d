#pragma once
// A closed tube along +x with a chain of bones down its axis: the shape of a
// finger, a tail or a snake, for bone heat's tests (tests/engine) and its
// benchmark (bench/bind_bench.cpp).
//
// Inputs:
//   length, radius  the tube runs from x = 0 to x = length
//   rings, sides    rings of `sides` vertices each (rings ≥ 2, sides ≥ 3), plus
//                   one centre vertex per end cap: rings·sides + 2 vertices
//   bones           a chain of equal bones from x = 0 to x = length, each the
//                   parent of the next, its canonical +x along the tube
// Outputs:
//   V, F        the closed, consistently oriented triangle mesh
//   skeleton    bone i named "bone<i>", weight_index i
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "kinema/runtime/bone.h"

namespace kinema_test {

inline void tube_rig(double length, double radius, int rings, int sides, int bones, Eigen::MatrixXd& V,
                     Eigen::MatrixXi& F, kinema::Skeleton& skeleton) {
  V.resize(rings * sides + 2, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sides; ++s) {
      const double angle = 2.0 * M_PI * s / sides;
      V.row(r * sides + s) << length * r / (rings - 1), radius * std::cos(angle), radius * std::sin(angle);
    }
  const int start_cap = rings * sides, end_cap = start_cap + 1;
  V.row(start_cap) << 0, 0, 0;
  V.row(end_cap) << length, 0, 0;
  F.resize(2 * (rings - 1) * sides + 2 * sides, 3);
  int f = 0;
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < sides; ++s) {
      const int a = r * sides + s, b = r * sides + (s + 1) % sides, c = a + sides, d = b + sides;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  for (int s = 0; s < sides; ++s) {
    F.row(f++) << start_cap, (s + 1) % sides, s;
    F.row(f++) << end_cap, (rings - 1) * sides + s, (rings - 1) * sides + (s + 1) % sides;
  }
  skeleton.assign(bones, kinema::Bone{});
  for (int i = 0; i < bones; ++i) {
    kinema::Bone& bone = skeleton[i];
    bone.name = "bone" + std::to_string(i);
    bone.parent = i - 1;
    bone.weight_index = i;
    bone.length = length / bones;
    bone.rest_T = Eigen::Translation3d(length * i / bones, 0, 0);
  }
}

}  // namespace kinema_test

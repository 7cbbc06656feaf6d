#pragma once
// Two glTF rigs with rigid parts (mesh nodes without a skin), written by hand
// with gltf_test_file.h, and their node transforms worked out by hand:
//   mechanical_rig     three rigid parts and no skin at all: a base that
//                      slides, an arm below an animated pivot node (no mesh),
//                      and a wheel placed by a matrix
//   character_with_prop  a two-joint skinned chain whose second joint (the
//                      hand) holds a sword on a child node of its own
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "engine/gltf_test_file.h"

namespace gltf_test {

// One triangle, the mesh every rigid part below uses: (0,0,0), (1,0,0), (0,1,0).
inline const std::vector<Eigen::Vector3d>& triangle() {
  static const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  return points;
}

inline int add_triangle_mesh(GltfFile& f) {
  std::vector<float> positions, normals;
  for (const Eigen::Vector3d& p : triangle())
    for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p(c))), normals.push_back(c == 2 ? 1.0f : 0.0f);
  if (!f.doc.contains("meshes")) f.doc["meshes"] = json::array();
  f.doc["meshes"].push_back(
      {{"primitives", json::array({{{"attributes", {{"POSITION", f.floats(positions, "VEC3", 3)},
                                                   {"NORMAL", f.floats(normals, "VEC3", 3)}}}}})}});
  return static_cast<int>(f.doc["meshes"].size()) - 1;
}

inline Eigen::Affine3d rz(double degrees) {
  return Eigen::Affine3d(Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
}
inline Eigen::Affine3d rx(double degrees) {
  return Eigen::Affine3d(Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()));
}
inline Eigen::Affine3d move(double x, double y, double z) { return Eigen::Affine3d(Eigen::Translation3d(x, y, z)); }

// Nodes: 0 "base" (triangle, translation (1,0,0), child 1); 1 "pivot" (no
// mesh, translation (0,2,0), rotation 90° about z, child 2); 2 "arm"
// (triangle, translation (1,0,0), scale (2,1,1)); 3 "wheel" (triangle, matrix
// translate (0,0,3) · rotate 90° about x). One animation over [0, 1] s: the
// base slides from x = 1 to x = 3, the pivot turns from 90° to 180° about z
// (LINEAR, so slerp). Expected bones: base, arm (parent base), wheel.
inline GltfFile mechanical_rig() {
  GltfFile f;
  const int mesh = add_triangle_mesh(f);
  const double h = std::sqrt(0.5);
  const Eigen::Matrix4d wheel = (move(0, 0, 3) * rx(90)).matrix();
  json matrix = json::array();
  for (int i = 0; i < 16; ++i) matrix.push_back(wheel(i % 4, i / 4));
  f.doc["nodes"] = json::array({{{"name", "base"}, {"mesh", mesh}, {"translation", {1, 0, 0}}, {"children", {1}}},
                                {{"name", "pivot"}, {"translation", {0, 2, 0}}, {"rotation", {0, 0, h, h}}, {"children", {2}}},
                                {{"name", "arm"}, {"mesh", mesh}, {"translation", {1, 0, 0}}, {"scale", {2, 1, 1}}},
                                {{"name", "wheel"}, {"mesh", mesh}, {"matrix", matrix}}});
  f.doc["scenes"] = json::array({{{"nodes", {0, 3}}}});
  add_channel(f, 0, "translation", "LINEAR", {0, 1}, {1, 0, 0, 3, 0, 0});
  add_channel(f, 1, "rotation", "LINEAR", {0, 1}, {0, 0, float(h), float(h), 0, 0, 1, 0});
  return f;
}

// The mechanical rig's node globals at time t in [0, 1] of its animation,
// composed by hand from the values above.
struct MechanicalPose {
  Eigen::Affine3d base, arm, wheel;
};
inline MechanicalPose mechanical_pose(double t) {
  MechanicalPose pose;
  pose.base = move(1 + 2 * t, 0, 0);
  const Eigen::Affine3d pivot = pose.base * move(0, 2, 0) * rz(90 + 90 * t);
  pose.arm = pivot * move(1, 0, 0) * Eigen::Scaling(2.0, 1.0, 1.0);
  pose.wheel = move(0, 0, 3) * rx(90);
  return pose;
}

// Nodes 0, 1: joints "shoulder" at the origin and "hand" at (1,0,0) (bind
// pose = node rest pose); node 2: the skinned arm (vertices on the shoulder
// and on the hand); node 3: "sword", child of the hand, translation
// (0.5,0,0) and rotation 90° about z, holding the triangle. One animation over
// [0, 1] s turns the hand from 0° to 90° about z. Expected bones: shoulder,
// hand, sword (parent hand).
inline GltfFile character_with_prop() {
  ChainRig rig;
  rig.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0};
  rig.joint_sets = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  rig.weight_sets = {{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  GltfFile f = chain_rig(rig);
  f.doc["nodes"][0]["name"] = "shoulder";
  f.doc["nodes"][1]["name"] = "hand";
  f.doc["nodes"][1]["children"] = {3};
  const int mesh = add_triangle_mesh(f);
  const double h = std::sqrt(0.5);
  f.doc["nodes"].push_back({{"name", "sword"}, {"mesh", mesh}, {"translation", {0.5, 0, 0}}, {"rotation", {0, 0, h, h}}});
  add_channel(f, 1, "rotation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0, float(h), float(h)});
  return f;
}

// The sword's node global at time t in [0, 1], by hand.
inline Eigen::Affine3d sword_pose(double t) { return move(1, 0, 0) * rz(90 * t) * move(0.5, 0, 0) * rz(90); }

}  // namespace gltf_test

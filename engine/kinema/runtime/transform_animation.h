#pragma once
// Animation of a node hierarchy by translation / rotation / scale channels, as
// glTF 2.0 stores it, sampled exactly per the glTF specification (SPEC §4).
//
// Bones map to nodes; a bone's pose transform is G(node, t) · inverse_bind,
// which maps bind (rest) space to pose space like forward_kinematics' T.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

struct NodeTRS {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

struct TransformChannel {
  enum class Path { Translation, Rotation, Scale };
  enum class Sampler { Step, Linear, CubicSpline };
  int node = -1;
  Path path = Path::Translation;
  Sampler sampler = Sampler::Linear;
  std::vector<double> times;   // strictly increasing, seconds
  // Key values, 3 (T, S) or 4 (R, x y z w) numbers per value; CUBICSPLINE
  // stores (in-tangent, value, out-tangent) per key as glTF does.
  std::vector<double> values;
};

struct TransformAnimation {
  std::vector<int> node_parent;          // #nodes, -1 for a scene root
  std::vector<NodeTRS> node_rest;        // #nodes, the file's TRS of each node
  std::vector<Eigen::Affine3d> node_matrix;  // #nodes, used instead of TRS where has_matrix
  std::vector<char> node_has_matrix;     // #nodes
  std::vector<TransformChannel> channels;
  std::vector<int> bone_node;                 // #bones, the node of each bone
  std::vector<Eigen::Affine3d> inverse_bind;  // #bones
  double start = 0.0, end = 0.0;              // range of all channels' times
};

// Pose transforms of every bone at time t (clamped to each sampler's range).
//
// Inputs:
//   animation  a validated transform animation
//   t          seconds
// Outputs:
//   T          #bones maps from bind space to pose space
void sample_transform_animation(const TransformAnimation& animation, double t, Transforms& T);

}  // namespace kinema

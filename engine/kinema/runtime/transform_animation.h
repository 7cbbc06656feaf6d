#pragma once
// Animation of a node hierarchy by translation / rotation / scale channels, as
// glTF 2.0 stores it, sampled exactly per the glTF specification (SPEC §4).
//
// Bones map to nodes; a bone's pose transform is G(node, t) · inverse_bind,
// which maps bind (rest) space to pose space like forward_kinematics' T.
#include <Eigen/Geometry>
#include <array>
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
  int animation = -1;  // the glTF animation it was read from, or -1 (export keeps that one as it came)

  // Caches filled by prepare_transform_animation, so sampling allocates nothing:
  std::vector<int> evaluation_order;               // nodes the bones depend on, parents first
  std::vector<std::array<int, 3>> node_channels;  // #nodes, channel animating T, R, S, or -1
  std::vector<Eigen::Affine3d> bind;               // #bones, inverse_bind⁻¹
};

// glTF's cubic spline (2.0, Appendix C) between two keys: a and b point at
// the keys' values (`width` numbers each), laid out per key as glTF stores
// CUBICSPLINE output, in-tangent, value, out-tangent, so a's out-tangent
// follows a and b's in-tangent precedes b; tangents are per second, the keys
// h seconds apart, s the fraction of the way from a to b.
//
// Outputs:
//   out  width numbers
void cubic_spline_between(const double* a, const double* b, int width, double h, double s, double* out);

// Checks an animation's structure and fills its caches; call it once after
// building one, before sampling.
//
// Throws kinema::Error(source, place, problem) for:
//   - node arrays (parent, rest, matrix, has_matrix) of different sizes
//   - a parent out of range, or a parent cycle above a bone's node
//   - a channel whose node is out of range or has a matrix, or a second
//     channel on the same node and path
//   - a channel with no times, times not finite or not strictly increasing
//   - a value count other than #times × (3 for CUBICSPLINE) × (3, or 4 for rotation),
//     or a value that is not finite; CUBICSPLINE with fewer than two keys
//   - bone_node and inverse_bind of different sizes, a bone node out of range,
//     or an inverse bind matrix that is not finite
void prepare_transform_animation(const std::string& source, TransformAnimation& animation);

// Pose transforms of every bone at time t (clamped to each sampler's range).
// Allocates nothing once T and this thread's node scratch have their size.
//
// Inputs:
//   animation  a transform animation passed through prepare_transform_animation
//   t          seconds
// Outputs:
//   T          #bones maps from bind space to pose space
void sample_transform_animation(const TransformAnimation& animation, double t, Transforms& T);

// Every node's local transform at time t: its channels where it has them,
// its rest TRS (or matrix) elsewhere.
//
// Inputs:
//   animation  as for sample_transform_animation
//   t          seconds
// Outputs:
//   local      #nodes local transforms
void sample_node_locals(const TransformAnimation& animation, double t, std::vector<Eigen::Affine3d>& local);

// Each bone's motion relative to its parent bone at time t, T_parent⁻¹ · T_b
// (T_b for a root), so that forward kinematics with these as Bone::motion and
// zero angles gives back sample_transform_animation's T. Computed from the
// node locals between the two joints, not by inverting T_parent.
//
// Inputs:
//   animation  as for sample_transform_animation
//   skeleton   #bones bones whose parents are the animation's joint hierarchy
//   t          seconds
// Bones past the animation's own (added in Kinema's skeleton editing) get
// the identity.
//
// Outputs:
//   motion     #bones maps of rest space: how each bone moves as its parent sees it
void sample_bone_motion(const TransformAnimation& animation, const Skeleton& skeleton, double t, Transforms& motion);

// The bone a bone's motion (sample_bone_motion) is relative to: its nearest
// ancestor among the animation's own bones, since bones added in Kinema
// between them have no motion; -1 for none.
int animated_parent(const TransformAnimation& animation, const Skeleton& skeleton, int bone);

}  // namespace kinema

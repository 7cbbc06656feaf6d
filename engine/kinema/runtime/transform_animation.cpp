#include "kinema/runtime/transform_animation.h"

#include <algorithm>
#include <cmath>

#include "kinema/runtime/error.h"

namespace kinema {

namespace {

int path_slot(TransformChannel::Path path) {
  switch (path) {
    case TransformChannel::Path::Translation: return 0;
    case TransformChannel::Path::Rotation: return 1;
    case TransformChannel::Path::Scale: return 2;
  }
  return 0;
}

const char* path_name(TransformChannel::Path path) {
  static const char* names[] = {"translation", "rotation", "scale"};
  return names[path_slot(path)];
}

int value_width(const TransformChannel& channel) {
  return channel.path == TransformChannel::Path::Rotation ? 4 : 3;
}

void check_channel(const std::string& source, const TransformAnimation& animation, int c) {
  const TransformChannel& channel = animation.channels[c];
  const std::string place = "channels[" + std::to_string(c) + "]";
  const int nodes = static_cast<int>(animation.node_parent.size());
  if (channel.node < 0 || channel.node >= nodes)
    throw Error(source, place, "node " + std::to_string(channel.node) + " does not exist");
  if (animation.node_has_matrix[channel.node])
    throw Error(source, place, "animates node " + std::to_string(channel.node) +
                                   ", which has a matrix (glTF allows only TRS nodes to be animated)");
  if (channel.times.empty()) throw Error(source, place, "has no key times");
  for (size_t k = 0; k < channel.times.size(); ++k) {
    if (!std::isfinite(channel.times[k]))
      throw Error(source, place, "key time " + std::to_string(k) + " is not finite");
    if (k > 0 && !(channel.times[k] > channel.times[k - 1]))
      throw Error(source, place, "key times are not strictly increasing at key " + std::to_string(k));
  }
  const bool cubic = channel.sampler == TransformChannel::Sampler::CubicSpline;
  if (cubic && channel.times.size() < 2)
    throw Error(source, place, "CUBICSPLINE needs at least two keys");
  const size_t expected = channel.times.size() * (cubic ? 3 : 1) * value_width(channel);
  if (channel.values.size() != expected)
    throw Error(source, place, std::to_string(channel.values.size()) + " key values, expected " +
                                   std::to_string(expected));
  for (const double v : channel.values)
    if (!std::isfinite(v)) throw Error(source, place, "a key value is not finite");
}

// Value of key k (for CUBICSPLINE the value, not a tangent), as glTF lays them out.
const double* key_value(const TransformChannel& channel, size_t k, int width) {
  const bool cubic = channel.sampler == TransformChannel::Sampler::CubicSpline;
  return channel.values.data() + (cubic ? (3 * k + 1) : k) * width;
}

// The channel's value at t, per the glTF 2.0 specification, Appendix C.
void sample_channel(const TransformChannel& channel, double t, double out[4]) {
  const int width = value_width(channel);
  const std::vector<double>& times = channel.times;
  const size_t n = times.size();
  auto copy = [&](const double* v) { std::copy(v, v + width, out); };
  if (n == 1 || t <= times.front()) return copy(key_value(channel, 0, width));
  if (t >= times.back()) return copy(key_value(channel, n - 1, width));
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double h = times[k + 1] - times[k];
  const double s = (t - times[k]) / h;
  const double* a = key_value(channel, k, width);
  const double* b = key_value(channel, k + 1, width);
  switch (channel.sampler) {
    case TransformChannel::Sampler::Step:
      return copy(a);
    case TransformChannel::Sampler::Linear:
      if (channel.path == TransformChannel::Path::Rotation) {
        // Eigen's slerp takes the shorter arc (it flips b when a·b < 0).
        const Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
        const Eigen::Quaterniond q = qa.slerp(s, qb);
        out[0] = q.x(), out[1] = q.y(), out[2] = q.z(), out[3] = q.w();
      } else {
        for (int c = 0; c < width; ++c) out[c] = a[c] + s * (b[c] - a[c]);
      }
      return;
    case TransformChannel::Sampler::CubicSpline: {
      cubic_spline_between(a, b, width, h, s, out);
      if (channel.path == TransformChannel::Path::Rotation) {
        const double norm = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        for (int c = 0; c < 4; ++c) out[c] /= norm;
      }
      return;
    }
  }
}

}  // namespace

void cubic_spline_between(const double* a, const double* b, int width, double h, double s, double* out) {
  const double* out_tangent_a = a + width;
  const double* in_tangent_b = b - width;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  for (int c = 0; c < width; ++c) out[c] = h00 * a[c] + h10 * h * out_tangent_a[c] + h01 * b[c] + h11 * h * in_tangent_b[c];
}

void prepare_transform_animation(const std::string& source, TransformAnimation& animation) {
  const size_t nodes = animation.node_parent.size();
  if (animation.node_rest.size() != nodes || animation.node_matrix.size() != nodes ||
      animation.node_has_matrix.size() != nodes)
    throw Error(source, "nodes", "parent, rest, matrix and has_matrix lists differ in size");
  for (size_t i = 0; i < nodes; ++i) {
    const int parent = animation.node_parent[i];
    if (parent < -1 || parent >= static_cast<int>(nodes))
      throw Error(source, "nodes[" + std::to_string(i) + "]", "parent " + std::to_string(parent) + " does not exist");
  }
  animation.node_channels.assign(nodes, {-1, -1, -1});
  for (size_t c = 0; c < animation.channels.size(); ++c) {
    check_channel(source, animation, static_cast<int>(c));
    const TransformChannel& channel = animation.channels[c];
    int& slot = animation.node_channels[channel.node][path_slot(channel.path)];
    if (slot >= 0)
      throw Error(source, "channels[" + std::to_string(c) + "]",
                  std::string("animates the ") + path_name(channel.path) + " of node " +
                      std::to_string(channel.node) + " again (channels[" + std::to_string(slot) + "] does already)");
    slot = static_cast<int>(c);
  }
  if (animation.bone_node.size() != animation.inverse_bind.size())
    throw Error(source, "bones", "bone_node and inverse_bind differ in size");
  // Order the nodes the bones need, parents first: mark each bone's ancestor
  // chain, then emit every marked chain root-down. A chain longer than the node
  // count has gone round a cycle.
  std::vector<char> state(nodes, 0);  // 0 not needed, 1 needed, 2 emitted
  std::vector<int> chain;
  animation.evaluation_order.clear();
  animation.bind.resize(animation.inverse_bind.size());
  for (size_t b = 0; b < animation.bind.size(); ++b) animation.bind[b] = animation.inverse_bind[b].inverse();
  for (size_t b = 0; b < animation.bone_node.size(); ++b) {
    const int node = animation.bone_node[b];
    const std::string place = "bones[" + std::to_string(b) + "]";
    if (node < 0 || node >= static_cast<int>(nodes))
      throw Error(source, place, "node " + std::to_string(node) + " does not exist");
    if (!animation.inverse_bind[b].matrix().allFinite() ||
        !(std::abs(animation.inverse_bind[b].linear().determinant()) > 1e-300))
      throw Error(source, place, "inverse bind matrix is not finite or not invertible");
    chain.clear();
    for (int i = node; i >= 0 && state[i] != 2; i = animation.node_parent[i]) {
      if (chain.size() >= nodes)
        throw Error(source, "nodes[" + std::to_string(node) + "]", "is its own ancestor (parent cycle)");
      chain.push_back(i);
    }
    for (auto i = chain.rbegin(); i != chain.rend(); ++i) {
      state[*i] = 2;
      animation.evaluation_order.push_back(*i);
    }
  }
}

namespace {

// Node i's local transform at time t.
Eigen::Affine3d node_local_at(const TransformAnimation& animation, int i, double t) {
  if (animation.node_has_matrix[i]) return animation.node_matrix[i];
  const NodeTRS& rest = animation.node_rest[i];
  const std::array<int, 3>& channel = animation.node_channels[i];
  double v[4];
  Eigen::Vector3d translation = rest.translation, scale = rest.scale;
  Eigen::Quaterniond rotation = rest.rotation;
  if (channel[0] >= 0) sample_channel(animation.channels[channel[0]], t, v), translation = {v[0], v[1], v[2]};
  if (channel[1] >= 0) sample_channel(animation.channels[channel[1]], t, v), rotation = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
  if (channel[2] >= 0) sample_channel(animation.channels[channel[2]], t, v), scale = {v[0], v[1], v[2]};
  Eigen::Affine3d local;
  local.linear() = rotation.toRotationMatrix() * scale.asDiagonal();
  local.translation() = translation;
  local.makeAffine();
  return local;
}

// Local and global transforms of the nodes the bones depend on, at time t.
void sample_nodes(const TransformAnimation& animation, double t, std::vector<Eigen::Affine3d>& local,
                  std::vector<Eigen::Affine3d>& global) {
  local.resize(animation.node_parent.size());
  global.resize(animation.node_parent.size());
  for (const int i : animation.evaluation_order) {
    local[i] = node_local_at(animation, i, t);
    const int parent = animation.node_parent[i];
    global[i] = parent < 0 ? local[i] : global[parent] * local[i];
  }
}

// Node transforms kept per thread so playback allocates once.
thread_local std::vector<Eigen::Affine3d> node_local, node_global;

}  // namespace

void sample_transform_animation(const TransformAnimation& animation, double t, Transforms& T) {
  sample_nodes(animation, t, node_local, node_global);
  T.resize(animation.bone_node.size());
  for (size_t b = 0; b < T.size(); ++b) T[b] = node_global[animation.bone_node[b]] * animation.inverse_bind[b];
}

void sample_node_locals(const TransformAnimation& animation, double t, std::vector<Eigen::Affine3d>& local) {
  local.resize(animation.node_parent.size());
  for (std::size_t i = 0; i < local.size(); ++i) local[i] = node_local_at(animation, static_cast<int>(i), t);
}

int animated_parent(const TransformAnimation& animation, const Skeleton& skeleton, int bone) {
  int parent = skeleton[bone].parent;
  while (parent >= static_cast<int>(animation.bone_node.size())) parent = skeleton[parent].parent;
  return parent;
}

void sample_bone_motion(const TransformAnimation& animation, const Skeleton& skeleton, double t, Transforms& motion) {
  sample_nodes(animation, t, node_local, node_global);
  motion.resize(skeleton.size());
  for (size_t b = 0; b < skeleton.size(); ++b) {
    // A bone added in Kinema (after the file's) has no node: the animation does not move it.
    if (b >= animation.bone_node.size()) {
      motion[b] = Eigen::Affine3d::Identity();
      continue;
    }
    const int node = animation.bone_node[b], parent = animated_parent(animation, skeleton, static_cast<int>(b));
    if (parent < 0) {
      motion[b] = node_global[node] * animation.inverse_bind[b];
      continue;
    }
    // T_parent⁻¹ · T_b = bind_parent · (G_parent_node⁻¹ · G_node) · IBM_b, where the middle factor is
    // the product of the locals from the parent's node down to this node: no animated matrix is
    // inverted, so a joint scaled to zero still passes its motion on exactly.
    const int parent_node = animation.bone_node[parent];
    Eigen::Affine3d path = Eigen::Affine3d::Identity();
    int n = node;
    for (; n >= 0 && n != parent_node; n = animation.node_parent[n]) path = node_local[n] * path;
    if (n < 0) path = node_global[parent_node].inverse() * node_global[node];  // parent not an ancestor node
    motion[b] = animation.bind[parent] * path * animation.inverse_bind[b];
  }
}

}  // namespace kinema

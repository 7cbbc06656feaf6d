#pragma once
// glTF files with morph targets, written by hand with gltf_test_file.h, and a
// double-precision reference of what glTF 2.0 (§3.7.2.2, Appendix C) says they
// show, evaluated from the file's JSON and bytes alone (ReferenceGltf), never
// through the loader:
//   morph_chain_rig      the two-joint chain with a two-primitive mesh and two
//                        targets ("smile" with NORMAL deltas, "blink"), default
//                        weights in mesh.weights, a clip turning the hand
//                        while a LINEAR weights channel runs over [0, 2] s
//   morph_prop_rig       a rigid mesh node (no skin, placed by TRS) whose
//                        mesh has one target, its weights on a STEP or
//                        CUBICSPLINE channel
//   reference_posed      every mesh node's vertices, by node, primitive and
//                        vertex: p + Σ w·Δp, then skinned (Σ w·G·IBM) or
//                        placed by the node's global transform
//   kinema_posed         what Kinema shows of a loaded model at a time of a
//                        clip, to hold up against the reference
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/gltf_test_file.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/pose_at.h"
#include "kinema/runtime/skin_job.h"

namespace gltf_test {

// The model's vertices at time t of a clip (-1: none): morphed, then skinned
// by LBS, in double precision.
inline Eigen::MatrixXd kinema_posed(const kinema::Model& model, int clip, double t) {
  kinema::Skeleton skeleton;
  kinema::Transforms T;
  kinema::pose_at(model, clip, t, skeleton, T);
  Eigen::MatrixXd V, N, U, NU;
  kinema::morph_mesh(model.morphs, kinema::morph_weights_at(model, clip, t), model.V, model.N, V, N);
  kinema::skin_reference(kinema::SkinningMethod::Lbs, model.skin, V, N, T, U, NU);
  return U;
}

// Two triangles, one per primitive: the first on the shoulder (joint 0), the
// second with its vertices shared half and half, or on the hand.
inline GltfFile morph_chain_rig() {
  GltfFile f;
  json nodes = json::array();
  nodes.push_back({{"name", "shoulder"}, {"children", {1}}});
  nodes.push_back({{"name", "hand"}, {"translation", {1.0, 0.0, 0.0}}});
  const std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                                  1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1};
  const std::vector<std::vector<float>> positions = {{0, 0, 0, 0.5f, 0, 0, 0, 0.5f, 0}, {1, 0, 0, 2, 0, 0, 1, 1, 0}};
  const std::vector<std::vector<std::uint8_t>> joints = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                                                         {0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  const std::vector<std::vector<float>> weights = {{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
                                                   {0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  // smile: moves vertex 1 of each primitive (and tilts its normal); blink:
  // vertex 2 of the second primitive only. Every other delta is zero.
  const std::vector<std::vector<float>> smile = {{0, 0, 0, 0, 0.25f, 0, 0, 0, 0}, {0, 0, 0, 0, 0.5f, 0.25f, 0, 0, 0}};
  const std::vector<std::vector<float>> smile_normals = {{0, 0, 0, 0.5f, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0.5f, 0, 0, 0, 0}};
  const std::vector<std::vector<float>> blink = {{0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, -0.5f, 0, 1}};
  json primitives = json::array();
  for (int p = 0; p < 2; ++p) {
    const std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    json attributes = {{"POSITION", f.floats(positions[p], "VEC3", 3)},
                       {"NORMAL", f.floats(normals, "VEC3", 3)},
                       {"JOINTS_0", f.add_accessor(bytes_of(joints[p]), kUnsignedByte, "VEC4", 3)},
                       {"WEIGHTS_0", f.floats(weights[p], "VEC4", 4)}};
    json targets = json::array({{{"POSITION", f.floats(smile[p], "VEC3", 3)}, {"NORMAL", f.floats(smile_normals[p], "VEC3", 3)}},
                                {{"POSITION", f.floats(blink[p], "VEC3", 3)}}});
    primitives.push_back({{"attributes", attributes}, {"targets", targets}});
  }
  nodes.push_back({{"name", "face"}, {"mesh", 0}, {"skin", 0}});
  f.doc["nodes"] = nodes;
  f.doc["meshes"] = json::array({{{"name", "face"},
                                  {"primitives", primitives},
                                  {"weights", {0.25, 0.0}},
                                  {"extras", {{"targetNames", {"smile", "blink"}}}}}});
  f.doc["skins"] = json::array({{{"joints", {0, 1}}, {"inverseBindMatrices", f.floats(ibm, "MAT4", 16)}}});
  f.doc["scenes"] = json::array({{{"nodes", {0, 2}}}});
  const double h = std::sqrt(0.5);
  add_channel(f, 1, "rotation", "LINEAR", {0, 2}, {0, 0, 0, 1, 0, 0, float(h), float(h)});
  // weights: (0, 0) at 0 s, (1, 0.5) at 1 s, (0.2, 1) at 2 s.
  const int input = f.floats({0, 1, 2}, "SCALAR", 1);
  const int output = f.floats({0, 0, 1, 0.5f, 0.2f, 1}, "SCALAR", 1);
  json& animation = f.doc["animations"][0];
  animation["samplers"].push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
  animation["channels"].push_back({{"sampler", animation["samplers"].size() - 1}, {"target", {{"node", 2}, {"path", "weights"}}}});
  return f;
}

// Node 0 "lid": translation (1,2,0), rotation 90° about z, scale 2, holding
// one triangle with one target ("open": vertex 2 up by 1 along z). Animated
// by a weights channel with the given interpolation: STEP keys (0, 1, 0.5) at
// 0, 1, 2 s; CUBICSPLINE keys 0 and 1 at 0 and 2 s, with out-tangent 1 at the
// first and in-tangent -1 at the last (per second).
inline GltfFile morph_prop_rig(const std::string& interpolation) {
  GltfFile f;
  const double h = std::sqrt(0.5);
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0}, normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> open = {0, 0, 0, 0, 0, 0, 0, 0, 1};
  json primitive = {{"attributes", {{"POSITION", f.floats(positions, "VEC3", 3)}, {"NORMAL", f.floats(normals, "VEC3", 3)}}},
                    {"targets", json::array({{{"POSITION", f.floats(open, "VEC3", 3)}}})}};
  f.doc["meshes"] = json::array({{{"primitives", json::array({primitive})}, {"extras", {{"targetNames", {"open"}}}}}});
  f.doc["nodes"] = json::array(
      {{{"name", "lid"}, {"mesh", 0}, {"translation", {1, 2, 0}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}}});
  f.doc["scenes"] = json::array({{{"nodes", {0}}}});
  std::vector<float> times, values;
  if (interpolation == "STEP") times = {0, 1, 2}, values = {0, 1, 0.5f};
  else times = {0, 2}, values = {0, 0, 1, -1, 1, 0};  // (in, value, out) per key
  const int input = f.floats(times, "SCALAR", 1);
  const int output = f.floats(values, "SCALAR", 1);
  f.doc["animations"] = json::array(
      {{{"samplers", json::array({{{"input", input}, {"output", output}, {"interpolation", interpolation}}})},
        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  return f;
}

// A node's morph weights at time t of animation a (-1: none), per glTF: the
// weights channel (STEP, LINEAR, CUBICSPLINE), else node.weights, else
// mesh.weights, else 0.
inline std::vector<double> reference_weights(const ReferenceGltf& g, int node, int a, double t) {
  const json& n = g.doc["nodes"][node];
  const json& mesh = g.doc["meshes"][n["mesh"].get<int>()];
  const std::size_t targets = mesh["primitives"][0].value("targets", json::array()).size();
  std::vector<double> w(targets, 0.0);
  if (mesh.contains("weights")) w = mesh["weights"].get<std::vector<double>>();
  if (n.contains("weights")) w = n["weights"].get<std::vector<double>>();
  if (a < 0 || !g.doc.contains("animations")) return w;
  const json& animation = g.doc["animations"][a];
  for (const json& channel : animation["channels"]) {
    if (channel["target"]["path"] != "weights" || channel["target"]["node"] != node) continue;
    const json& sampler = animation["samplers"][channel["sampler"].get<int>()];
    const std::vector<double> times = g.floats(sampler["input"]), values = g.floats(sampler["output"]);
    const std::string interpolation = sampler.value("interpolation", "LINEAR");
    const bool cubic = interpolation == "CUBICSPLINE";
    const std::size_t keys = times.size(), m = targets;
    auto value = [&](std::size_t k, std::size_t i) { return values[(cubic ? 3 * k + 1 : k) * m + i]; };
    std::size_t k = 0;
    while (k + 1 < keys && times[k + 1] <= t) ++k;
    for (std::size_t i = 0; i < m; ++i) {
      if (t <= times.front() || k + 1 >= keys) {
        w[i] = value(t <= times.front() ? 0 : keys - 1, i);
        continue;
      }
      const double td = times[k + 1] - times[k], s = (t - times[k]) / td;
      if (interpolation == "STEP") w[i] = value(k, i);
      else if (!cubic) w[i] = (1 - s) * value(k, i) + s * value(k + 1, i);
      else {
        const double b = values[(3 * k + 2) * m + i], a1 = values[(3 * (k + 1)) * m + i];
        w[i] = (2 * s * s * s - 3 * s * s + 1) * value(k, i) + td * (s * s * s - 2 * s * s + s) * b +
               (-2 * s * s * s + 3 * s * s) * value(k + 1, i) + td * (s * s * s - s * s) * a1;
      }
    }
  }
  return w;
}

// Every mesh node's vertices at time t of animation a (-1: rest), by node,
// primitive and vertex: morphed, then skinned or placed by the node.
inline std::vector<Eigen::Vector3d> reference_posed(const ReferenceGltf& g, int a, double t) {
  std::vector<Eigen::Vector3d> out;
  const json& nodes = g.doc["nodes"];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const json& n = nodes[i];
    if (!n.contains("mesh")) continue;
    const std::vector<double> w = reference_weights(g, static_cast<int>(i), a, t);
    std::vector<Eigen::Matrix4d> joint_matrices;
    if (n.contains("skin"))
      for (std::size_t k = 0; k < g.doc["skins"][n["skin"].get<int>()]["joints"].size(); ++k)
        joint_matrices.push_back(g.joint_matrix(n["skin"], static_cast<int>(k), a, t));
    const Eigen::Matrix4d node_global = g.global(static_cast<int>(i), a, t);
    for (const json& p : g.doc["meshes"][n["mesh"].get<int>()]["primitives"]) {
      std::vector<double> v = g.numbers(p["attributes"]["POSITION"]);
      const json targets = p.value("targets", json::array());
      for (std::size_t ti = 0; ti < targets.size(); ++ti) {
        if (!targets[ti].contains("POSITION")) continue;
        const std::vector<double> d = g.floats(targets[ti]["POSITION"]);
        for (std::size_t c = 0; c < v.size(); ++c) v[c] += w[ti] * d[c];
      }
      for (std::size_t j = 0; j < v.size() / 3; ++j) {
        const Eigen::Vector4d q(v[3 * j], v[3 * j + 1], v[3 * j + 2], 1.0);
        if (!n.contains("skin")) {
          out.push_back((node_global * q).head<3>());
          continue;
        }
        const json& attributes = p["attributes"];
        Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
        double sum = 0.0;
        for (int set = 0; attributes.contains("JOINTS_" + std::to_string(set)); ++set) {
          const std::vector<double> joints = g.numbers(attributes["JOINTS_" + std::to_string(set)]);
          const std::vector<double> weights = g.numbers(attributes["WEIGHTS_" + std::to_string(set)]);
          for (int c = 0; c < 4; ++c) {
            M += weights[4 * j + c] * joint_matrices[static_cast<std::size_t>(joints[4 * j + c])];
            sum += weights[4 * j + c];
          }
        }
        out.push_back(((M / sum) * q).head<3>());
      }
    }
  }
  return out;
}

// The largest distance between a posed mesh's rows and the reference's
// vertices; infinity when their counts differ.
inline double largest_difference(const Eigen::MatrixXd& U, const std::vector<Eigen::Vector3d>& expected) {
  if (U.rows() != static_cast<Eigen::Index>(expected.size())) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t j = 0; j < expected.size(); ++j) worst = std::max(worst, (U.row(j).transpose() - expected[j]).norm());
  return worst;
}

}  // namespace gltf_test

#pragma once
// Test support for the glTF tests, independent of the loader under test:
//   GltfFile        builds tiny glTF documents (JSON + one buffer) and writes
//                   them as .gltf (embedded data: URI or external .bin) or .glb
//   chain_rig       a chain of joints along +x, one unit apart, with a mesh
//   ReferenceGltf   reads a .gltf/.glb with nlohmann_json and its own base64
//                   decoding, and evaluates LINEAR/STEP animations by hand, to
//                   check the loader's results by another route
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace gltf_test {

using nlohmann::json;

constexpr int kByte = 5120, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;

inline std::string base64_encode(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
  }
  return out;
}

inline std::string base64_decode(const std::string& text) {
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (const char c : text) {
    int x;
    if (c >= 'A' && c <= 'Z') x = c - 'A';
    else if (c >= 'a' && c <= 'z') x = c - 'a' + 26;
    else if (c >= '0' && c <= '9') x = c - '0' + 52;
    else if (c == '+') x = 62;
    else if (c == '/') x = 63;
    else continue;  // '=' padding
    v = (v << 6) | x;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((v >> bits) & 0xFF);
    }
  }
  return out;
}

template <typename T>
std::string bytes_of(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

struct GltfFile {
  json doc = {{"asset", {{"version", "2.0"}}}, {"bufferViews", json::array()}, {"accessors", json::array()}};
  std::string bin;

  // Appends bytes in their own buffer view (4-byte aligned); returns the view.
  int add_view(const std::string& bytes, int stride = 0) {
    while (bin.size() % 4) bin += '\0';
    json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) view["byteStride"] = stride;
    bin += bytes;
    doc["bufferViews"].push_back(view);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }

  int add_accessor(const std::string& bytes, int component, const std::string& type, std::size_t count,
                   bool normalized = false) {
    json accessor = {{"bufferView", add_view(bytes)}, {"componentType", component}, {"type", type}, {"count", count}};
    if (normalized) accessor["normalized"] = true;
    doc["accessors"].push_back(accessor);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }

  int floats(const std::vector<float>& v, const std::string& type, int width) {
    return add_accessor(bytes_of(v), kFloat, type, v.size() / width);
  }

  std::string text(const std::string& buffer_uri = "") const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()},
                                 {"uri", buffer_uri.empty() ? "data:application/octet-stream;base64," + base64_encode(bin)
                                                            : buffer_uri}}});
    return d.dump(1);
  }

  void write_gltf(const std::string& path, const std::string& buffer_uri = "") const {
    std::ofstream(path, std::ios::binary) << text(buffer_uri);
  }

  std::string glb() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string j = d.dump();
    while (j.size() % 4) j += ' ';
    std::string b = bin;
    while (b.size() % 4) b += '\0';
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    return "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + b.size())) +
           u32(static_cast<std::uint32_t>(j.size())) + "JSON" + j + u32(static_cast<std::uint32_t>(b.size())) +
           std::string("BIN\0", 4) + b;
  }
};

// Joints 0..n-1 are nodes 0..n-1, a chain along +x one unit apart (joint k at
// (k, 0, 0) in bind space); node n holds the mesh: one triangle per three
// positions, with the given influences (4 per set and vertex).
struct ChainRig {
  int joints = 2;
  std::vector<float> positions;                   // #V·3
  std::vector<std::vector<std::uint8_t>> joint_sets;  // per set, #V·4
  std::vector<std::vector<float>> weight_sets;        // per set, #V·4 (FLOAT weights)
};

inline GltfFile chain_rig(const ChainRig& rig) {
  GltfFile f;
  json nodes = json::array();
  std::vector<float> ibm;
  for (int k = 0; k < rig.joints; ++k) {
    json node = {{"name", "joint" + std::to_string(k)}};
    if (k > 0) node["translation"] = {1.0, 0.0, 0.0};
    if (k + 1 < rig.joints) node["children"] = {k + 1};
    nodes.push_back(node);
    const std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -float(k), 0, 0, 1};
    ibm.insert(ibm.end(), m.begin(), m.end());
  }
  json attributes = {{"POSITION", f.floats(rig.positions, "VEC3", 3)}};
  const std::size_t v = rig.positions.size() / 3;
  for (std::size_t s = 0; s < rig.joint_sets.size(); ++s) {
    attributes["JOINTS_" + std::to_string(s)] = f.add_accessor(bytes_of(rig.joint_sets[s]), kUnsignedByte, "VEC4", v);
    attributes["WEIGHTS_" + std::to_string(s)] = f.floats(rig.weight_sets[s], "VEC4", 4);
  }
  nodes.push_back({{"mesh", 0}, {"skin", 0}});
  f.doc["nodes"] = nodes;
  f.doc["meshes"] = json::array({{{"primitives", json::array({{{"attributes", attributes}}})}}});
  json joints = json::array();
  for (int k = 0; k < rig.joints; ++k) joints.push_back(k);
  f.doc["skins"] = json::array({{{"joints", joints}, {"inverseBindMatrices", f.floats(ibm, "MAT4", 16)}}});
  f.doc["scenes"] = json::array({{{"nodes", {0, rig.joints}}}});
  return f;
}

// A two-joint chain whose three vertices all follow joint 0 fully.
inline GltfFile two_joint_rig() {
  ChainRig rig;
  rig.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  rig.joint_sets = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  rig.weight_sets = {{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}};
  return chain_rig(rig);
}

// Adds an animation with one channel; values as glTF lays them out.
inline void add_channel(GltfFile& f, int node, const std::string& path, const std::string& interpolation,
                        const std::vector<float>& times, const std::vector<float>& values) {
  const int width = path == "rotation" ? 4 : 3;
  const int input = f.floats(times, "SCALAR", 1);
  const int output = f.floats(values, width == 4 ? "VEC4" : "VEC3", width);
  if (!f.doc.contains("animations")) f.doc["animations"] = json::array({{{"channels", json::array()}, {"samplers", json::array()}}});
  json& animation = f.doc["animations"][0];
  animation["samplers"].push_back({{"input", input}, {"output", output}, {"interpolation", interpolation}});
  animation["channels"].push_back({{"sampler", animation["samplers"].size() - 1}, {"target", {{"node", node}, {"path", path}}}});
}

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Unit quaternion slerp along the shorter arc, written out from its formula.
inline Eigen::Quaterniond slerp(Eigen::Quaterniond a, Eigen::Quaterniond b, double s) {
  double d = a.coeffs().dot(b.coeffs());
  if (d < 0) b.coeffs() = -b.coeffs(), d = -d;
  Eigen::Quaterniond q;
  if (d > 1 - 1e-15) {  // too close for sin θ to divide by: the chord is the arc
    q.coeffs() = (1 - s) * a.coeffs() + s * b.coeffs();
    return q;
  }
  const double theta = std::acos(d);
  q.coeffs() = (std::sin((1 - s) * theta) * a.coeffs() + std::sin(s * theta) * b.coeffs()) / std::sin(theta);
  return q;
}

struct ReferenceGltf {
  json doc;
  std::vector<std::string> buffers;

  explicit ReferenceGltf(const std::string& path) {
    const std::string bytes = read_all(path);
    if (bytes.compare(0, 4, "glTF") == 0) {
      std::uint32_t json_length, bin_length;
      std::memcpy(&json_length, bytes.data() + 12, 4);
      doc = json::parse(bytes.substr(20, json_length));
      std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
      buffers.push_back(bytes.substr(20 + json_length + 8, bin_length));
    } else {
      doc = json::parse(bytes);
      for (const json& b : doc["buffers"]) {
        const std::string uri = b["uri"];
        buffers.push_back(base64_decode(uri.substr(uri.find(',') + 1)));
      }
    }
  }

  // A FLOAT accessor's numbers, element by element.
  std::vector<double> floats(int index) const {
    const json& a = doc["accessors"][index];
    const json& view = doc["bufferViews"][a["bufferView"].get<int>()];
    const int width = std::map<std::string, int>{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}}.at(a["type"]);
    const std::size_t stride = view.value("byteStride", 4 * width);
    const std::size_t start = view.value("byteOffset", 0) + a.value("byteOffset", 0);
    const std::string& buffer = buffers[view["buffer"].get<int>()];
    std::vector<double> out;
    for (std::size_t e = 0; e < a["count"].get<std::size_t>(); ++e)
      for (int c = 0; c < width; ++c) {
        float x;
        std::memcpy(&x, buffer.data() + start + e * stride + 4 * c, 4);
        out.push_back(x);
      }
    return out;
  }

  int parent(int node) const {
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i)
      for (const json& c : doc["nodes"][i].value("children", json::array()))
        if (c.get<int>() == node) return static_cast<int>(i);
    return -1;
  }

  // The node's local matrix at time t of animation a (-1: rest), LINEAR and STEP only.
  Eigen::Matrix4d local(int node, int a, double t) const {
    const json& n = doc["nodes"][node];
    if (n.contains("matrix")) {
      Eigen::Matrix4d m;
      for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = n["matrix"][i];
      return m;
    }
    std::vector<double> T = n.value("translation", std::vector<double>{0, 0, 0});
    std::vector<double> R = n.value("rotation", std::vector<double>{0, 0, 0, 1});
    std::vector<double> S = n.value("scale", std::vector<double>{1, 1, 1});
    if (a >= 0) {
      const json& animation = doc["animations"][a];
      for (const json& channel : animation["channels"]) {
        if (channel["target"]["node"] != node || channel["target"]["path"] == "weights") continue;
        const json& sampler = animation["samplers"][channel["sampler"].get<int>()];
        const std::vector<double> times = floats(sampler["input"]), values = floats(sampler["output"]);
        const std::string path = channel["target"]["path"];
        const std::size_t w = path == "rotation" ? 4 : 3, n_keys = times.size();
        std::size_t k = 0;
        while (k + 1 < n_keys && times[k + 1] <= t) ++k;
        double s = 0;
        if (k + 1 < n_keys && t > times[k]) s = (t - times[k]) / (times[k + 1] - times[k]);
        if (sampler.value("interpolation", "LINEAR") == "STEP") s = 0;
        std::vector<double> v(w);
        const std::size_t k1 = std::min(k + 1, n_keys - 1);
        if (path == "rotation") {
          const Eigen::Quaterniond q0(values[4 * k + 3], values[4 * k], values[4 * k + 1], values[4 * k + 2]);
          const Eigen::Quaterniond q1(values[4 * k1 + 3], values[4 * k1], values[4 * k1 + 1], values[4 * k1 + 2]);
          const Eigen::Quaterniond q = slerp(q0.normalized(), q1.normalized(), s);
          v = {q.x(), q.y(), q.z(), q.w()};
        } else {
          for (std::size_t c = 0; c < w; ++c) v[c] = (1 - s) * values[w * k + c] + s * values[w * k1 + c];
        }
        (path == "translation" ? T : path == "rotation" ? R : S) = v;
      }
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = Eigen::Quaterniond(R[3], R[0], R[1], R[2]).normalized().toRotationMatrix() *
                              Eigen::Vector3d(S[0], S[1], S[2]).asDiagonal();
    m.topRightCorner<3, 1>() = Eigen::Vector3d(T[0], T[1], T[2]);
    return m;
  }

  Eigen::Matrix4d global(int node, int a, double t) const {
    const int p = parent(node);
    return p < 0 ? local(node, a, t) : global(p, a, t) * local(node, a, t);
  }

  Eigen::Matrix4d inverse_bind(int skin, int k) const {
    const json& s = doc["skins"][skin];
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (!s.contains("inverseBindMatrices")) return m;
    const std::vector<double> all = floats(s["inverseBindMatrices"]);
    for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = all[16 * k + i];
    return m;
  }

  // The joint matrix G(joint) · IBM of joint k of skin s.
  Eigen::Matrix4d joint_matrix(int skin, int k, int a, double t) const {
    return global(doc["skins"][skin]["joints"][k], a, t) * inverse_bind(skin, k);
  }

  // Any accessor's numbers (FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT; normalised
  // integers mapped to [0, 1] as glTF says), element by element.
  std::vector<double> numbers(int index) const {
    const json& a = doc["accessors"][index];
    const json& view = doc["bufferViews"][a["bufferView"].get<int>()];
    const int width = std::map<std::string, int>{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}}.at(a["type"]);
    const int component = a["componentType"];
    const std::size_t bytes = component == 5126 ? 4 : component == 5123 ? 2 : 1;
    const std::size_t stride = view.value("byteStride", bytes * width);
    const std::size_t start = view.value("byteOffset", 0) + a.value("byteOffset", 0);
    const std::string& buffer = buffers[view["buffer"].get<int>()];
    const bool normalised = a.value("normalized", false);
    std::vector<double> out;
    for (std::size_t e = 0; e < a["count"].get<std::size_t>(); ++e)
      for (int c = 0; c < width; ++c) {
        const char* at = buffer.data() + start + e * stride + bytes * c;
        double x;
        if (component == 5126) {
          float f;
          std::memcpy(&f, at, 4);
          x = f;
        } else if (component == 5123) {
          std::uint16_t u;
          std::memcpy(&u, at, 2);
          x = normalised ? u / 65535.0 : u;
        } else {
          x = normalised ? static_cast<std::uint8_t>(*at) / 255.0 : static_cast<std::uint8_t>(*at);
        }
        out.push_back(x);
      }
    return out;
  }

  // glTF skinning in double of every skinned vertex (by node, primitive,
  // vertex) at time t of animation a: Σ w_k · G(joint_k) · IBM_k · p over
  // every JOINTS_n/WEIGHTS_n set, weights divided by their sum.
  std::vector<Eigen::Vector3d> skinned(int a, double t) const {
    std::vector<Eigen::Vector3d> out;
    for (const json& n : doc["nodes"]) {
      if (!n.contains("mesh") || !n.contains("skin")) continue;
      const int skin = n["skin"];
      std::vector<Eigen::Matrix4d> joint_matrices;
      for (std::size_t k = 0; k < doc["skins"][skin]["joints"].size(); ++k)
        joint_matrices.push_back(joint_matrix(skin, static_cast<int>(k), a, t));
      for (const json& p : doc["meshes"][n["mesh"].get<int>()]["primitives"]) {
        const json& attributes = p["attributes"];
        const std::vector<double> v = numbers(attributes["POSITION"]);
        std::vector<std::vector<double>> joints, weights;
        for (int set = 0; attributes.contains("JOINTS_" + std::to_string(set)); ++set) {
          joints.push_back(numbers(attributes["JOINTS_" + std::to_string(set)]));
          weights.push_back(numbers(attributes["WEIGHTS_" + std::to_string(set)]));
        }
        for (std::size_t j = 0; j < v.size() / 3; ++j) {
          Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
          double sum = 0.0;
          for (std::size_t set = 0; set < joints.size(); ++set)
            for (int c = 0; c < 4; ++c) {
              const double w = weights[set][4 * j + c];
              M += w * joint_matrices[static_cast<std::size_t>(joints[set][4 * j + c])];
              sum += w;
            }
          const Eigen::Matrix4d blend = sum > 0.0 ? Eigen::Matrix4d(M / sum) : Eigen::Matrix4d::Identity();
          const Eigen::Vector4d q = blend *
                                    Eigen::Vector4d(v[3 * j], v[3 * j + 1], v[3 * j + 2], 1.0);
          out.push_back(q.head<3>());
        }
      }
    }
    return out;
  }

  // Raw POSITION values of every skinned primitive, by node, primitive, vertex.
  std::vector<double> skinned_positions() const {
    std::vector<double> out;
    for (const json& n : doc["nodes"]) {
      if (!n.contains("mesh") || !n.contains("skin")) continue;
      for (const json& p : doc["meshes"][n["mesh"].get<int>()]["primitives"]) {
        const std::vector<double> v = floats(p["attributes"]["POSITION"]);
        out.insert(out.end(), v.begin(), v.end());
      }
    }
    return out;
  }
};

}  // namespace gltf_test

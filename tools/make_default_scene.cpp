// make_default_scene: writes Kinema's own default scene, a branching figure in
// the course rig format (SPEC §6), so the project ships a rig it made itself.
//
//   make_default_scene OUT_DIR        writes OUT_DIR/figure.json, figure.ply, figure.dmat
//   make_default_scene --check DIR    exits 1 unless DIR's files equal freshly made ones,
//                                     byte for byte (the committed assets/default test)
//
// The figure: 16 bones (pelvis, spine, neck, head, two arms of clavicle, upper
// arm, forearm and hand, two legs of thigh and shin), each wrapped in a closed
// capsule of outward-facing counter-clockwise triangles; weights blend each
// joint smoothly over a short distance along the bones; a 4 s looping clip
// waves the right arm, lowers the left and nods the head; IK constrains the hands.
//
// The output is deterministic: every position and weight is rounded to a
// multiple of 2^-24, so last-bit differences between math libraries (sin, cos)
// or floating-point contraction settings cannot change a byte.
#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace {

using Eigen::Vector3d;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 24;     // vertices around each capsule ring
constexpr int kCapRings = 8;      // rings on each hemispherical cap
constexpr double kRingSpacing = 0.03;  // metres between body rings

double quantize(double x) { return std::round(std::ldexp(x, 24)) / 16777216.0; }

// Lengths and positions are multiples of 1/128 m so the json prints them exactly.
constexpr double kUnit = 1.0 / 128.0;

struct BoneSpec {
  std::string name;
  int parent;
  Vector3d tail;       // rest position of the bone's tail, in units
  Vector3d direction;  // unit, rest direction of canonical +x
  Vector3d bend_axis;  // unit, rest direction of canonical +z (the bend axis)
  double length;       // units
  double radius;       // units
  Vector3d xzx_min, xzx_max;  // degrees
};

// Y up, the figure faces +z, so its left is +x. Bend axes are chosen so that
// positive bends are the natural ones: the spine and neck bend forward, the
// elbows fold the forearm forward, the knees fold the shin back.
std::vector<BoneSpec> figure_bones() {
  const Vector3d up(0, 1, 0), down(0, -1, 0), left(1, 0, 0), right(-1, 0, 0);
  const Vector3d x(1, 0, 0), y(0, 1, 0), minus_y(0, -1, 0);
  auto limits = [](double a, double b, double c) { return Vector3d(a, b, c); };
  return {
      {"pelvis", -1, {0, 122, 0}, up, x, 16, 17, limits(-180, -30, -180), limits(180, 30, 180)},
      {"spine", 0, {0, 138, 0}, up, x, 44, 13, limits(-40, -20, -30), limits(40, 60, 30)},
      {"neck", 1, {0, 182, 0}, up, x, 24, 6, limits(-60, -40, -30), limits(60, 40, 30)},
      {"head", 2, {0, 206, 0}, up, x, 20, 12, limits(-20, -30, 0), limits(20, 30, 0)},
      {"clavicle_l", 1, {2, 178, 0}, left, minus_y, 20, 7, limits(0, -15, -20), limits(0, 30, 20)},
      {"upper_arm_l", 4, {22, 178, 0}, left, minus_y, 36, 7, limits(-90, -90, -90), limits(90, 120, 90)},
      {"forearm_l", 5, {58, 178, 0}, left, minus_y, 32, 6, limits(-90, 0, 0), limits(90, 150, 0)},
      {"hand_l", 6, {90, 178, 0}, left, minus_y, 18, 5, limits(0, -70, -30), limits(0, 80, 30)},
      {"clavicle_r", 1, {-2, 178, 0}, right, y, 20, 7, limits(0, -15, -20), limits(0, 30, 20)},
      {"upper_arm_r", 8, {-22, 178, 0}, right, y, 36, 7, limits(-90, -90, -90), limits(90, 120, 90)},
      {"forearm_r", 9, {-58, 178, 0}, right, y, 32, 6, limits(-90, 0, 0), limits(90, 150, 0)},
      {"hand_r", 10, {-90, 178, 0}, right, y, 18, 5, limits(0, -70, -30), limits(0, 80, 30)},
      {"thigh_l", 0, {13, 122, 0}, down, x, 58, 10, limits(-45, -120, -45), limits(45, 30, 45)},
      {"shin_l", 12, {13, 64, 0}, down, x, 54, 8, limits(0, 0, 0), limits(0, 150, 0)},
      {"thigh_r", 0, {-13, 122, 0}, down, x, 58, 10, limits(-45, -120, -45), limits(45, 30, 45)},
      {"shin_r", 14, {-13, 64, 0}, down, x, 54, 8, limits(0, 0, 0), limits(0, 150, 0)},
  };
}

Eigen::Affine3d rest_transform(const BoneSpec& bone) {
  Eigen::Matrix3d R;
  R.col(0) = bone.direction;
  R.col(2) = bone.bend_axis;
  R.col(1) = bone.bend_axis.cross(bone.direction);
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = R;
  T.translation() = bone.tail * kUnit;
  return T;
}

struct Track {
  int bone;
  std::vector<std::pair<double, Vector3d>> keys;  // (seconds, degrees)
};

// A 4 s loop: every track's first and last keys are equal.
std::vector<Track> figure_animation() {
  return {
      {2, {{0, {0, 0, 0}}, {1, {0, 15, 0}}, {2, {0, -10, 0}}, {3, {0, 15, 0}}, {4, {0, 0, 0}}}},
      {3, {{0, {0, 0, 0}}, {2, {15, 0, 0}}, {4, {0, 0, 0}}}},
      // Left arm lowered 60 degrees: twist the bend plane down (θ3), then bend.
      {5, {{0, {0, 0, 0}}, {2, {0, 60, 80}}, {4, {0, 0, 0}}}},
      // Right arm: twist the upper arm so the elbow folds upward, then wave.
      {9, {{0, {0, 0, 0}}, {1, {80, 0, 0}}, {2, {85, 0, 0}}, {3, {80, 0, 0}}, {4, {0, 0, 0}}}},
      {10,
       {{0, {0, 0, 0}},
        {1, {0, 90, 0}},
        {1.5, {0, 60, 0}},
        {2, {0, 110, 0}},
        {2.5, {0, 60, 0}},
        {3, {0, 90, 0}},
        {4, {0, 0, 0}}}},
      {11, {{0, {0, 0, 0}}, {1.25, {0, 25, 0}}, {2.25, {0, -25, 0}}, {3.25, {0, 25, 0}}, {4, {0, 0, 0}}}},
  };
}

double smoothstep(double t) {
  t = std::min(1.0, std::max(0.0, t));
  return t * t * (3.0 - 2.0 * t);
}

struct Mesh {
  std::vector<Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  std::vector<std::vector<double>> W;  // per vertex, one weight per bone
};

// Half-width of the blend across the joint at the tail of `child`.
double blend_half_width(const std::vector<BoneSpec>& bones, int child) {
  const BoneSpec& c = bones[child];
  const BoneSpec& p = bones[c.parent];
  return std::min({0.6 * c.radius, 0.45 * c.length, 0.45 * p.length}) * kUnit;
}

// The child whose tail sits at bone i's tip, or -1: weights blend into it.
int tip_child(const std::vector<BoneSpec>& bones, int i) {
  const Vector3d tip = bones[i].tail + bones[i].length * bones[i].direction;
  for (int c = 0; c < static_cast<int>(bones.size()); ++c)
    if (bones[c].parent == i && (bones[c].tail - tip).norm() < 1e-9) return c;
  return -1;
}

void add_capsule(const std::vector<BoneSpec>& bones, int i, Mesh& mesh) {
  const BoneSpec& bone = bones[i];
  const double L = bone.length * kUnit, r = bone.radius * kUnit;
  const int body = std::max(2, static_cast<int>(std::ceil(L / kRingSpacing)));
  // Profile of the capsule along canonical +x: (x, ring radius), pole to pole.
  std::vector<std::pair<double, double>> profile;
  for (int k = 1; k <= kCapRings; ++k) {
    const double a = 0.5 * kPi * k / kCapRings;
    profile.emplace_back(-r * std::cos(a), r * std::sin(a));
  }
  for (int j = 1; j < body; ++j) profile.emplace_back(L * j / body, r);
  for (int k = 0; k < kCapRings; ++k) {
    const double a = 0.5 * kPi * (kCapRings - k) / kCapRings;
    profile.emplace_back(L + r * std::cos(a), r * std::sin(a));
  }

  const Eigen::Affine3d T = rest_transform(bone);
  const int child = tip_child(bones, i);
  const double tail_b = bone.parent >= 0 ? blend_half_width(bones, i) : 0.0;
  const double tip_b = child >= 0 ? blend_half_width(bones, child) : 0.0;
  auto add_vertex = [&](double x, double y, double z) {
    const Vector3d canonical(quantize(x), quantize(y), quantize(z));
    const Vector3d p = T * canonical;
    mesh.V.emplace_back(quantize(p.x()), quantize(p.y()), quantize(p.z()));
    std::vector<double> w(bones.size(), 0.0);
    const double u = canonical.x();
    // At most one neighbour shares the vertex: the blend zones never overlap.
    if (bone.parent >= 0 && u < tail_b) {
      const double to_parent = quantize(1.0 - smoothstep((u + tail_b) / (2 * tail_b)));
      w[bone.parent] = to_parent;
      w[i] = 1.0 - to_parent;
    } else if (child >= 0 && u > L - tip_b) {
      const double to_child = quantize(smoothstep((u - (L - tip_b)) / (2 * tip_b)));
      w[child] = to_child;
      w[i] = 1.0 - to_child;
    } else {
      w[i] = 1.0;
    }
    mesh.W.push_back(w);
  };

  const int first = static_cast<int>(mesh.V.size());
  add_vertex(-r, 0, 0);
  for (const auto& [x, rho] : profile)
    for (int s = 0; s < kSegments; ++s) {
      const double b = 2 * kPi * s / kSegments;
      add_vertex(x, rho * std::cos(b), rho * std::sin(b));
    }
  add_vertex(L + r, 0, 0);

  const int rings = static_cast<int>(profile.size());
  const int tail_pole = first, tip_pole = first + 1 + rings * kSegments;
  auto ring = [&](int k, int s) { return first + 1 + k * kSegments + (s % kSegments); };
  for (int s = 0; s < kSegments; ++s) {
    mesh.F.emplace_back(tail_pole, ring(0, s + 1), ring(0, s));
    for (int k = 0; k + 1 < rings; ++k) {
      mesh.F.emplace_back(ring(k, s), ring(k, s + 1), ring(k + 1, s));
      mesh.F.emplace_back(ring(k, s + 1), ring(k + 1, s + 1), ring(k + 1, s));
    }
    mesh.F.emplace_back(ring(rings - 1, s), ring(rings - 1, s + 1), tip_pole);
  }
}

std::string shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

json vector_json(const Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string figure_json(const std::vector<BoneSpec>& bones, const std::vector<Track>& animation) {
  std::string text = "{\n \"model\": {\"file\": \"figure.ply\"},\n \"weights\": {\"file\": \"figure.dmat\"},\n";
  text += " \"ik_constraints\": [7, 11],\n \"bones\": [\n";
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const BoneSpec& b = bones[i];
    const Eigen::Matrix4d M = rest_transform(b).matrix();
    json rest = json::array();
    for (int r = 0; r < 4; ++r) rest.push_back(json::array({M(r, 0) + 0.0, M(r, 1) + 0.0, M(r, 2) + 0.0, M(r, 3) + 0.0}));  // + 0.0 turns -0 into 0
    json bone = json::object();
    bone["name"] = b.name;
    bone["parent_id"] = b.parent;
    bone["weight_id"] = static_cast<int>(i);
    bone["length"] = b.length * kUnit;
    bone["xzx_min"] = vector_json(b.xzx_min);
    bone["xzx_max"] = vector_json(b.xzx_max);
    bone["rest_T"] = rest;
    text += "  " + bone.dump() + (i + 1 < bones.size() ? ",\n" : "\n");
  }
  text += " ],\n \"fk_animation\": [\n";
  for (std::size_t k = 0; k < animation.size(); ++k) {
    json keys = json::array();
    for (const auto& [t, xzx] : animation[k].keys) keys.push_back({{"t", t}, {"xzx", vector_json(xzx)}});
    const json track = {{"bone_id", animation[k].bone}, {"keys", keys}};
    text += "  " + track.dump() + (k + 1 < animation.size() ? ",\n" : "\n");
  }
  return text + " ]\n}\n";
}

template <class T>
void put_little_endian(std::string& bytes, T value) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  for (std::size_t i = 0; i < sizeof(T); ++i)
    bytes.push_back(static_cast<char>(raw[first == 1 ? i : sizeof(T) - 1 - i]));
}

// Binary little-endian PLY laid out like the course's own files.
std::string figure_ply(const Mesh& mesh) {
  std::string bytes = "ply\nformat binary_little_endian 1.0\ncomment Kinema default scene (tools/make_default_scene)\n";
  bytes += "element vertex " + std::to_string(mesh.V.size()) +
           "\nproperty double x\nproperty double y\nproperty double z\n";
  bytes += "element face " + std::to_string(mesh.F.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vector3d& v : mesh.V)
    for (int c = 0; c < 3; ++c) put_little_endian<double>(bytes, v[c]);
  for (const Eigen::Vector3i& f : mesh.F) {
    put_little_endian<std::uint8_t>(bytes, 3);
    for (int c = 0; c < 3; ++c) put_little_endian<std::int32_t>(bytes, f[c]);
  }
  return bytes;
}

// ASCII DMAT: "cols rows", then the values column by column.
std::string figure_dmat(const Mesh& mesh, std::size_t columns) {
  std::string text = std::to_string(columns) + " " + std::to_string(mesh.W.size()) + "\n";
  for (std::size_t c = 0; c < columns; ++c)
    for (const std::vector<double>& w : mesh.W) text += shortest(w[c]) + "\n";
  return text;
}

struct OutputFile {
  std::string name, content;
};

std::vector<OutputFile> make_scene() {
  const std::vector<BoneSpec> bones = figure_bones();
  Mesh mesh;
  for (int i = 0; i < static_cast<int>(bones.size()); ++i) add_capsule(bones, i, mesh);
  return {{"figure.json", figure_json(bones, figure_animation())},
          {"figure.ply", figure_ply(mesh)},
          {"figure.dmat", figure_dmat(mesh, bones.size())}};
}

int usage() {
  std::cerr << "usage: make_default_scene OUT_DIR\n"
               "       make_default_scene --check DIR   (exit 1 unless DIR holds exactly this scene)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    usage();
    return 0;
  }
  const bool check = args.size() == 2 && args[0] == "--check";
  if (!check && (args.size() != 1 || args[0].empty() || args[0][0] == '-')) return usage();
  const std::string dir = args.back();
  try {
    const std::vector<OutputFile> files = make_scene();
    if (check) {
      int differing = 0;
      for (const OutputFile& file : files) {
        const std::string path = (std::filesystem::path(dir) / file.name).string();
        if (kinema::read_file(path) != file.content) {
          std::cerr << "make_default_scene: " << path << " differs from what the generator makes now\n";
          ++differing;
        }
      }
      if (differing) {
        std::cerr << "make_default_scene: regenerate with: make_default_scene " << dir << "\n";
        return 1;
      }
      return 0;
    }
    std::filesystem::create_directories(dir);
    for (const OutputFile& file : files)
      kinema::write_file_atomically((std::filesystem::path(dir) / file.name).string(), file.content);
  } catch (const kinema::Error& e) {
    std::cerr << "make_default_scene: error: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "make_default_scene: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

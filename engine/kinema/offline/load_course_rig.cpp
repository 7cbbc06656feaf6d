#include "kinema/offline/load_course_rig.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "kinema/offline/file_io.h"
#include "kinema/offline/parse_json.h"
#include "kinema/offline/read_dmat.h"
#include "kinema/offline/read_ply.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/parents_first_order.h"
#include "kinema/runtime/per_vertex_normals.h"

namespace kinema {

namespace {

using nlohmann::json;

// The compact skin stores bone indices in 16 bits, with #bones itself kept
// for the palette's trailing identity.
constexpr std::size_t kMaxBones = 65535;

// A rig description is kilobytes; the parsed tree takes several times the
// text, so the text is capped well below read_file's general limit.
constexpr std::size_t kMaxJsonBytes = std::size_t(256) << 20;

// Tolerance for rest_T's rotation: the course files store rotations rounded
// to ~16 digits, so anything further from orthonormal is not a rotation.
constexpr double kRigidTolerance = 1e-6;

// Field access that names the file and the field in every complaint.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& place, const std::string& problem) const {
    throw Error(path_, place, problem);
  }

  const json& require(const json& object, const char* key, const std::string& place) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(place, std::string("missing field \"") + key + "\"");
    return *it;
  }

  const json* optional(const json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() || it->is_null() ? nullptr : &*it;
  }

  void expect_object(const json& value, const std::string& place) const {
    if (!value.is_object()) fail(place, "must be an object, not " + std::string(value.type_name()));
  }

  const json& array(const json& value, const std::string& place) const {
    if (!value.is_array()) fail(place, "must be an array, not " + std::string(value.type_name()));
    return value;
  }

  double number(const json& value, const std::string& place) const {
    if (!value.is_number()) fail(place, "must be a number, not " + std::string(value.type_name()));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(place, "must be a finite number");
    return x;
  }

  int integer(const json& value, const std::string& place) const {
    if (!value.is_number_integer())
      fail(place, "must be an integer, not " +
                      std::string(value.is_number() ? "the number " + value.dump() : value.type_name()));
    const bool fits = value.is_number_unsigned()
                          ? value.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<int>::max())
                          : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                value.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!fits) fail(place, value.dump() + " is out of range");
    return value.get<int>();
  }

  std::string string(const json& value, const std::string& place) const {
    if (!value.is_string()) fail(place, "must be a string, not " + std::string(value.type_name()));
    return value.get<std::string>();
  }

  Eigen::Vector3d vector3(const json& value, const std::string& place) const {
    array(value, place);
    if (value.size() != 3) fail(place, "must have 3 numbers, not " + std::to_string(value.size()));
    Eigen::Vector3d v;
    for (int c = 0; c < 3; ++c) v[c] = number(value[c], place + "[" + std::to_string(c) + "]");
    return v;
  }

  Eigen::Affine3d rigid(const json& value, const std::string& place) const {
    array(value, place);
    if (value.size() != 4) fail(place, "must have 4 rows, not " + std::to_string(value.size()));
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      const std::string row_place = place + "[" + std::to_string(r) + "]";
      array(value[r], row_place);
      if (value[r].size() != 4) fail(row_place, "must have 4 numbers, not " + std::to_string(value[r].size()));
      for (int c = 0; c < 4; ++c) M(r, c) = number(value[r][c], row_place + "[" + std::to_string(c) + "]");
    }
    if (M.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      fail(place, "the last row must be 0 0 0 1 (a rigid transform)");
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = R.determinant();
    if (orthogonality > kRigidTolerance || std::abs(det - 1.0) > kRigidTolerance)
      fail(place, "is not rigid: its rotation part is off orthonormal by " + std::to_string(orthogonality) +
                      " with determinant " + std::to_string(det) + " (scale, shear or reflection)");
    Eigen::Affine3d T;
    T.matrix() = M;
    return T;
  }

  // A path named in the json, kept inside the json's folder.
  std::string file(const json& root, const char* key) const {
    const json& entry = require(root, key, "");
    expect_object(entry, key);
    const std::string place = std::string(key) + ".file";
    const std::string name = string(require(entry, "file", key), place);
    try {
      return resolve_relative(path_, name);
    } catch (const Error& e) {
      fail(place, e.problem());
    }
  }

 private:
  const std::string& path_;
};

Bone read_bone(const Reader& in, const json& value, std::size_t i) {
  const std::string place = "bones[" + std::to_string(i) + "]";
  in.expect_object(value, place);
  Bone bone;
  if (const json* name = in.optional(value, "name"))
    bone.name = in.string(*name, place + ".name");
  else
    bone.name = "bone" + std::to_string(i);
  // Out-of-range parents and cycles are parents_first_order's to find.
  bone.parent = in.integer(in.require(value, "parent_id", place), place + ".parent_id");
  bone.weight_index = in.integer(in.require(value, "weight_id", place), place + ".weight_id");
  if (bone.weight_index < -1)
    in.fail(place + ".weight_id", "must be -1 (no weights) or a column of the weights, not " +
                                      std::to_string(bone.weight_index));
  bone.length = in.number(in.require(value, "length", place), place + ".length");
  if (bone.length < 0.0) in.fail(place + ".length", "must not be negative");
  bone.rest_T = in.rigid(in.require(value, "rest_T", place), place + ".rest_T");
  if (const json* lo = in.optional(value, "xzx_min")) bone.xzx_min = in.vector3(*lo, place + ".xzx_min");
  if (const json* hi = in.optional(value, "xzx_max")) bone.xzx_max = in.vector3(*hi, place + ".xzx_max");
  for (int c = 0; c < 3; ++c)
    if (bone.xzx_min[c] > bone.xzx_max[c])
      in.fail(place, "xzx_min[" + std::to_string(c) + "] = " + std::to_string(bone.xzx_min[c]) +
                         " is above xzx_max[" + std::to_string(c) + "] = " + std::to_string(bone.xzx_max[c]));
  if (const json* xzx = in.optional(value, "xzx")) {
    bone.xzx = in.vector3(*xzx, place + ".xzx");
    if ((bone.xzx.array() < bone.xzx_min.array()).any() || (bone.xzx.array() > bone.xzx_max.array()).any())
      in.fail(place + ".xzx", "angles lie outside [xzx_min, xzx_max]");
  }
  return bone;
}

Track read_track(const Reader& in, const json& value, std::size_t k, std::size_t bone_count) {
  const std::string place = "fk_animation[" + std::to_string(k) + "]";
  in.expect_object(value, place);
  Track track;
  const int bone = in.integer(in.require(value, "bone_id", place), place + ".bone_id");
  if (bone < 0 || bone >= static_cast<int>(bone_count))
    in.fail(place + ".bone_id",
            "bone " + std::to_string(bone) + " out of range [0, " + std::to_string(bone_count) + ")");
  track.bone = bone;
  if (const json* name = in.optional(value, "interpolation")) {
    const std::string text = in.string(*name, place + ".interpolation");
    if (!parse_interpolation(text, track.interpolation))
      in.fail(place + ".interpolation",
              "unknown interpolation \"" + text + "\" (expected catmull-rom, linear or step)");
  }
  const json& keys = in.array(in.require(value, "keys", place), place + ".keys");
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const std::string key_place = place + ".keys[" + std::to_string(j) + "]";
    in.expect_object(keys[j], key_place);
    const double t = in.number(in.require(keys[j], "t", key_place), key_place + ".t");
    track.keys.emplace_back(t, in.vector3(in.require(keys[j], "xzx", key_place), key_place + ".xzx"));
  }
  if (const int duplicate = sort_keys_by_time(track.keys); duplicate >= 0)
    in.fail(place, "bone " + std::to_string(bone) + " has two keys at t = " +
                       json(track.keys[duplicate].first).dump());
  return track;
}

std::vector<int> read_effectors(const Reader& in, const json& value, std::size_t bone_count) {
  const json list = value.is_array() ? value : json::array({value});
  std::vector<int> effectors;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string place = value.is_array() ? "ik_constraints[" + std::to_string(k) + "]" : "ik_constraints";
    const int bone = in.integer(list[k], place);
    if (bone < 0 || bone >= static_cast<int>(bone_count))
      in.fail(place, "bone " + std::to_string(bone) + " out of range [0, " + std::to_string(bone_count) + ")");
    if (std::find(effectors.begin(), effectors.end(), bone) != effectors.end())
      in.fail(place, "bone " + std::to_string(bone) + " is listed twice");
    effectors.push_back(bone);
  }
  return effectors;
}

}  // namespace

Model load_course_rig(const std::string& path) {
  const Reader in(path);
  const json root = parse_json(path, read_file(path, kMaxJsonBytes));
  in.expect_object(root, "top level");

  Model model;
  model.path = path;
  model.format = "course";

  const json& bones = in.array(in.require(root, "bones", ""), "bones");
  if (bones.empty()) in.fail("bones", "a rig needs at least one bone");
  if (bones.size() > kMaxBones - 1)
    in.fail("bones", std::to_string(bones.size()) + " bones, more than the limit of " +
                         std::to_string(kMaxBones - 1));
  for (std::size_t i = 0; i < bones.size(); ++i) model.skeleton.push_back(read_bone(in, bones[i], i));
  try {
    parents_first_order(model.skeleton);
  } catch (const Error& e) {
    in.fail(e.place(), e.problem());
  }

  if (const json* animation = in.optional(root, "fk_animation")) {
    in.array(*animation, "fk_animation");
    Clip clip;
    clip.name = "fk_animation";
    std::vector<int> track_of_bone(bones.size(), -1);
    for (std::size_t k = 0; k < animation->size(); ++k) {
      Track track = read_track(in, (*animation)[k], k, bones.size());
      int& first = track_of_bone[track.bone];
      if (first >= 0)
        in.fail("fk_animation[" + std::to_string(k) + "]",
                "a second track for bone " + std::to_string(track.bone) + " (the first is fk_animation[" +
                    std::to_string(first) + "])");
      first = static_cast<int>(k);
      if (!track.keys.empty()) clip.tracks.push_back(std::move(track));
    }
    if (!clip.tracks.empty()) model.clips.push_back(std::move(clip));
  }

  if (const json* constraints = in.optional(root, "ik_constraints"))
    model.ik_effectors = read_effectors(in, *constraints, bones.size());
  else
    model.ik_effectors = {static_cast<int>(bones.size()) - 1};  // the course viewer's choice

  const std::string mesh_path = in.file(root, "model");
  const std::string weights_path = in.file(root, "weights");
  read_ply(mesh_path, model.V, model.F);
  read_dmat(weights_path, model.W);
  if (model.W.rows() != model.V.rows())
    throw Error(weights_path, "header",
                std::to_string(model.W.rows()) + " rows of weights for the " + std::to_string(model.V.rows()) +
                    " vertices of " + mesh_path);
  for (std::size_t i = 0; i < model.skeleton.size(); ++i)
    if (model.skeleton[i].weight_index >= model.W.cols())
      in.fail("bones[" + std::to_string(i) + "].weight_id",
              "weight column " + std::to_string(model.skeleton[i].weight_index) + " but " + weights_path +
                  " has only " + std::to_string(model.W.cols()) + " columns");

  per_vertex_normals(model.V, model.F, model.N);
  model.renormalised_vertices = build_compact_skin(model.skeleton, model.V, model.W, kMaxInfluences, model.skin);
  return model;
}

}  // namespace kinema

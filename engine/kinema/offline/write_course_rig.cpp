#include "kinema/offline/write_course_rig.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema {
namespace {

using nlohmann::json;

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string ply_bytes(const Model& model) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by kinema\nelement vertex " +
                    std::to_string(model.V.rows()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                    std::to_string(model.F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  auto append = [&](const void* bytes, std::size_t size) { out.append(static_cast<const char*>(bytes), size); };
  for (Eigen::Index j = 0; j < model.V.rows(); ++j)
    for (int c = 0; c < 3; ++c) {
      const double value = model.V(j, c);
      append(&value, sizeof value);
    }
  for (Eigen::Index f = 0; f < model.F.rows(); ++f) {
    const unsigned char corners = 3;
    append(&corners, 1);
    for (int c = 0; c < 3; ++c) {
      const std::int32_t index = model.F(f, c);
      append(&index, sizeof index);
    }
  }
  return out;
}

std::string dmat_text(const Eigen::MatrixXd& W) {
  std::string out = std::to_string(W.cols()) + " " + std::to_string(W.rows()) + "\n";
  for (Eigen::Index c = 0; c < W.cols(); ++c)
    for (Eigen::Index j = 0; j < W.rows(); ++j) out += number_text(W(j, c)) + "\n";
  return out;
}

json limit(const Eigen::Vector3d& value) {
  json out = json::array();
  for (int c = 0; c < 3; ++c) out.push_back(std::isinf(value[c]) ? std::copysign(1e10, value[c]) : value[c]);
  return out;
}

}  // namespace

std::vector<std::string> write_course_rig(const Model& model, const std::string& path) {
  if (model.W.rows() != model.V.rows())
    throw Error(path, "", "the rig has no dense weights to write (" + std::to_string(model.W.rows()) + " rows for " +
                              std::to_string(model.V.rows()) + " vertices)");
  const std::filesystem::path json_path(path);
  const std::string stem = json_path.stem().string();
  const std::filesystem::path folder = json_path.parent_path();
  std::vector<std::string> left_out;

  json rig;
  rig["model"] = {{"file", stem + ".ply"}};
  rig["weights"] = {{"file", stem + ".dmat"}};
  json bones = json::array();
  for (const Bone& bone : model.skeleton) {
    if (bone.weight_index >= model.W.cols())
      throw Error(path, "bone " + bone.name, "weight column " + std::to_string(bone.weight_index) + " but the weights have " +
                                                std::to_string(model.W.cols()));
    json rows = json::array();
    for (int r = 0; r < 4; ++r) {
      json row = json::array();
      for (int c = 0; c < 4; ++c) row.push_back(bone.rest_T.matrix()(r, c));
      rows.push_back(row);
    }
    bones.push_back({{"name", bone.name},     {"parent_id", bone.parent}, {"weight_id", bone.weight_index},
                     {"length", bone.length}, {"rest_T", rows},           {"xzx", {bone.xzx[0], bone.xzx[1], bone.xzx[2]}},
                     {"xzx_min", limit(bone.xzx_min)}, {"xzx_max", limit(bone.xzx_max)}});
  }
  rig["bones"] = bones;
  if (!model.clips.empty()) {
    const Clip& clip = model.clips[0];
    json tracks = json::array();
    for (const Track& track : clip.tracks) {
      json keys = json::array();
      for (const auto& [t, xzx] : track.keys) keys.push_back({{"t", t}, {"xzx", {xzx[0], xzx[1], xzx[2]}}});
      tracks.push_back({{"bone_id", track.bone}, {"interpolation", interpolation_name(track.interpolation)}, {"keys", keys}});
    }
    rig["fk_animation"] = tracks;
    if (clip.transforms) left_out.push_back("clip " + clip.name + "'s transform animation (only its angle keys are kept)");
    if (!clip.morph_channels.empty() || !clip.morph_tracks.empty()) left_out.push_back("clip " + clip.name + "'s morph weights");
    if (!clip.translation_tracks.empty()) left_out.push_back("clip " + clip.name + "'s joint offsets (root motion)");
    for (size_t k = 1; k < model.clips.size(); ++k)
      left_out.push_back("clip " + model.clips[k].name + " (a course rig holds one clip)");
  }
  rig["ik_constraints"] = model.ik_effectors;
  if (!model.materials.empty() || model.UV.size())
    left_out.push_back("the mesh's materials, UVs and textures (a course rig is drawn as clay)");

  write_file_atomically((folder / (stem + ".ply")).string(), ply_bytes(model));
  write_file_atomically((folder / (stem + ".dmat")).string(), dmat_text(model.W));
  write_file_atomically(path, rig.dump(2) + "\n");
  return left_out;
}

}  // namespace kinema

#include "kinema/offline/export_gltf.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include "kinema/offline/encode_png.h"
#include "kinema/offline/export_gltf_parts.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/parents_first_order.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/pose_at.h"

namespace kinema {

namespace {

using namespace gltf_export;

// L_i = G_parent⁻¹ · G_i with G_i = T_i · rest_T_i, for every bone.
void joint_locals(const Skeleton& skeleton, const Transforms& T, std::vector<LocalTRS>& locals) {
  const std::size_t n = skeleton.size();
  std::vector<Eigen::Affine3d> G(n);
  for (std::size_t i = 0; i < n; ++i) G[i] = T[i] * skeleton[i].rest_T;
  locals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int parent = skeleton[i].parent;
    locals[i] = local_trs(parent < 0 ? G[i] : G[parent].inverse() * G[i]);
  }
}

// Joint globals composed from locals, parents first, as a viewer composes them.
void compose(const Skeleton& skeleton, const std::vector<int>& order, const std::vector<LocalTRS>& locals,
             std::vector<Eigen::Affine3d>& G) {
  G.resize(locals.size());
  for (const int i : order) G[i] = skeleton[i].parent < 0 ? affine(locals[i]) : G[skeleton[i].parent] * affine(locals[i]);
}

// Samples a clip: the grid and keys of sample_times, refined (refined_samples)
// where playback strays from the true pose. The stray of a joint is its
// origin's offset plus the change of its linear part (Frobenius norm,
// bounding how far it moves a point) times the model size.
std::vector<Sample> sample_clip(const Model& model, int clip_index, double fps, double size) {
  const std::string place = "clips[" + std::to_string(clip_index) + "]";
  const std::vector<int> order = parents_first_order(model.skeleton);
  Skeleton posed;
  Transforms T;
  auto sample_at = [&](float t) {
    Sample sample{t, {}};
    pose_at(model, clip_index, t, posed, T);
    joint_locals(model.skeleton, T, sample.locals);
    for (const LocalTRS& L : sample.locals)
      if (!L.translation.allFinite() || !L.rotation.coeffs().allFinite() || !L.scale.allFinite())
        throw Error(model.path, place, "the pose at t = " + std::to_string(t) + " s is not finite");
    return sample;
  };
  std::vector<Eigen::Affine3d> played, truth;
  auto stray = [&](const std::vector<LocalTRS>& interpolated, const Sample& exact) {
    compose(model.skeleton, order, interpolated, played);
    compose(model.skeleton, order, exact.locals, truth);
    double worst = 0.0;
    for (std::size_t i = 0; i < played.size(); ++i)
      worst = std::max(worst, (played[i].translation() - truth[i].translation()).norm() +
                                  (played[i].linear() - truth[i].linear()).norm() * size);
    return worst / size;
  };
  return refined_samples(sample_times(model.clips[clip_index], fps), sample_at, stray);
}

// Writes one clip as an animation; returns the number of sample times.
std::size_t add_animation(const Model& model, int clip_index, double fps, const std::vector<LocalTRS>& rest,
                          const std::vector<MorphedMesh>& morphed, Buffer& buffer, json& animations) {
  const Clip& clip = model.clips[clip_index];
  const double size = model_size(model.V);
  const std::vector<Sample> samples = sample_clip(model, clip_index, fps, size);
  std::vector<float> times;
  for (const Sample& sample : samples) times.push_back(sample.t);

  json samplers = json::array(), channels = json::array();
  const auto [tmin, tmax] = bounds(times, 1);
  const int input = add_accessor(buffer, times, kFloat, "SCALAR", times.size(), 0, tmin, tmax);
  for (std::size_t i = 0; i < model.skeleton.size(); ++i)
    add_node_channels(samples, i, static_cast<int>(i), rest[i], size, false, input, buffer, samplers, channels);
  add_weights_channels(model, clip, morphed, times, fps, buffer, samplers, channels);
  // glTF needs at least one channel per animation: a clip that holds the rest
  // pose still keeps its name and time range through bone 0's rotation.
  if (channels.empty()) add_node_channels(samples, 0, 0, rest[0], size, true, input, buffer, samplers, channels);
  json animation = {{"samplers", samplers}, {"channels", channels}};
  if (!clip.name.empty()) animation["name"] = clip.name;
  if (clip.length > 0) animation["extras"] = {{"kinema", {{"length", clip.length}}}};
  animations.push_back(animation);
  return times.size();
}

// glTF's sampler codes for a texture's modes, as load_gltf reads them.
int wrap_code(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat: return 10497;
    case TextureWrap::MirroredRepeat: return 33648;
    case TextureWrap::ClampToEdge: return 33071;
  }
  return 10497;
}

json sampler_json(const Texture& t) {
  const bool nearest = t.min_filter == TextureFilter::Nearest;
  int min_filter = nearest ? 9728 : 9729;  // NEAREST, LINEAR
  if (t.mipmaps)  // NEAREST_MIPMAP_NEAREST 9984, LINEAR_MIPMAP_NEAREST 9985, NEAREST_MIPMAP_LINEAR 9986, LINEAR_MIPMAP_LINEAR 9987
    min_filter = 9984 + (nearest ? 0 : 1) + (t.mipmap_filter == TextureFilter::Nearest ? 0 : 2);
  return {{"magFilter", t.mag_filter == TextureFilter::Nearest ? 9728 : 9729},
          {"minFilter", min_filter},
          {"wrapS", wrap_code(t.wrap_s)},
          {"wrapT", wrap_code(t.wrap_t)}};
}

json material_json(const Material& m) {
  json pbr = {{"baseColorFactor", json::array({m.base_colour(0), m.base_colour(1), m.base_colour(2), m.base_colour(3)})},
              {"metallicFactor", m.metallic},
              {"roughnessFactor", m.roughness}};
  if (m.base_colour_texture >= 0) pbr["baseColorTexture"] = {{"index", m.base_colour_texture}};
  json material = {{"pbrMetallicRoughness", pbr}};
  if (!m.name.empty()) material["name"] = m.name;
  return material;
}

// The compact influences as glTF wants them: weights ≥ 0 (negatives clamped,
// each vertex renormalised), in as many sets of four as the busiest vertex
// needs. Measures how far the clamp moves each touched vertex, by LBS, under
// every probe pose: each bone bent by 90° alone (a bound over all poses would
// be the compact_skin.h one; these are what a user does first).
void gltf_influences(const Model& m, std::vector<std::uint16_t>& bones, std::vector<float>& weights, int& stride,
                     WeightClamp& clamp) {
  const CompactSkin& skin = m.skin;
  const int slots = skin.influences;
  const std::size_t vertices = skin.vertex_count();
  std::vector<std::size_t> touched;
  int most = 1;
  for (std::size_t j = 0; j < vertices; ++j) {
    int kept = 0;
    bool negative = false;
    for (int k = 0; k < slots; ++k) {
      const float w = skin.weights[j * slots + k];
      kept += w > 0.0f;
      if (w < 0.0f) {
        negative = true;
        ++clamp.clamped;
        clamp.smallest = std::min(clamp.smallest, static_cast<double>(w));
      }
    }
    most = std::max(most, kept);
    if (negative) touched.push_back(j);
  }
  stride = (most + 3) / 4 * 4;
  bones.assign(vertices * stride, 0);
  weights.assign(vertices * stride, 0.0f);
  std::vector<float> original(touched.size() * slots), clamped(touched.size() * slots);
  std::size_t next_touched = 0;
  for (std::size_t j = 0; j < vertices; ++j) {
    double sum = 0.0;
    for (int k = 0; k < slots; ++k) sum += std::max(0.0f, skin.weights[j * slots + k]);
    int out = 0;
    const bool is_touched = next_touched < touched.size() && touched[next_touched] == j;
    for (int k = 0; k < slots; ++k) {
      const float w = skin.weights[j * slots + k];
      const float kept = w > 0.0f ? static_cast<float>(w / sum) : 0.0f;
      if (is_touched) {
        original[next_touched * slots + k] = w;
        clamped[next_touched * slots + k] = kept;
      }
      if (kept <= 0.0f) continue;
      bones[j * stride + out] = skin.bones()[j * slots + k];
      weights[j * stride + out] = kept;
      ++out;
    }
    next_touched += is_touched;
  }
  if (touched.empty()) return;
  const std::size_t n = m.skeleton.size();
  for (std::size_t probe = 0; probe < n; ++probe) {
    Skeleton posed = m.skeleton;
    for (Bone& bone : posed) bone.xzx.setZero();
    posed[probe].xzx = Eigen::Vector3d(0.0, 90.0, 0.0);
    Transforms T;
    forward_kinematics(posed, T);
    for (std::size_t t = 0; t < touched.size(); ++t) {
      const Eigen::Vector3d v = m.V.row(touched[t]).transpose();
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      for (int k = 0; k < slots; ++k) {
        const std::size_t bone = skin.bones()[touched[t] * slots + k];
        const double change = static_cast<double>(clamped[t * slots + k]) - original[t * slots + k];
        if (change != 0.0 && bone < n) shift += change * (T[bone] * v);
        else if (change != 0.0) shift += change * v;
      }
      clamp.shift = std::max(clamp.shift, shift.norm());
    }
  }
  clamp.probe_poses = static_cast<int>(n);
}

}  // namespace

void GltfExportJob::Validate() const {
  if (!model) throw Error("<export>", "", "no model to export");
  const Model& m = *model;
  const std::string& file = m.path;
  const std::size_t n = m.skeleton.size();
  if (n == 0) throw Error(file, "bones", "the model has no bones");
  if (n > kMaxExportBones)
    throw Error(file, "bones", std::to_string(n) + " bones, more than glTF export's " + std::to_string(kMaxExportBones));
  try {
    parents_first_order(m.skeleton);
  } catch (const Error& e) {
    throw Error(file, e.place(), e.problem());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Affine3d& rest_T = m.skeleton[i].rest_T;
    if (!rest_T.matrix().allFinite() || !(std::abs(rest_T.linear().determinant()) > 1e-12))
      throw Error(file, "bones[" + std::to_string(i) + "].rest_T", "is not finite or not invertible");
  }
  if (m.V.rows() == 0 || m.V.cols() != 3) throw Error(file, "mesh", "no vertices to export (V must be #V×3)");
  if (!m.V.allFinite()) throw Error(file, "mesh", "a vertex position is not finite");
  const Eigen::Index vertices = m.V.rows();
  if (m.F.rows() == 0 || m.F.cols() != 3) throw Error(file, "mesh", "no triangles to export (F must be #F×3)");
  if (m.F.minCoeff() < 0 || m.F.maxCoeff() >= vertices)
    throw Error(file, "mesh", "a triangle names a vertex outside [0, " + std::to_string(vertices) + ")");
  if (m.N.size() != 0 && (m.N.rows() != vertices || m.N.cols() != 3))
    throw Error(file, "mesh", "normals are not #V×3");
  if (m.skin.influences < 1 || m.skin.influences > kMaxInfluences)
    throw Error(file, "skin", std::to_string(m.skin.influences) + " influences per vertex, outside [1, " +
                                  std::to_string(kMaxInfluences) + "]");
  if (m.skin.vertex_count() != static_cast<std::size_t>(vertices) ||
      m.skin.bones().size() != m.skin.weights.size())
    throw Error(file, "skin", "influences for " + std::to_string(m.skin.vertex_count()) + " vertices, the mesh has " +
                                  std::to_string(vertices));
  if (m.skin.largest_bone() > n)
    throw Error(file, "skin", "an influence names bone " + std::to_string(m.skin.largest_bone()) + ", past the last");
  for (std::size_t t = 0; t < m.ik_targets.size(); ++t)
    if (m.ik_targets[t].bone < 0 || m.ik_targets[t].bone >= static_cast<int>(n) || !m.ik_targets[t].position.allFinite())
      throw Error(file, "ik_targets[" + std::to_string(t) + "]", "names no bone of the model or is not finite");
  std::vector<int> vertex_part(vertices, -1), face_part(m.F.rows(), -1);
  std::vector<char> bone_has_part(n, 0);
  for (std::size_t k = 0; k < m.rigid_parts.size(); ++k) {
    const RigidPart& part = m.rigid_parts[k];
    const std::string place = "rigid_parts[" + std::to_string(k) + "]";
    if (part.bone < 0 || part.bone >= static_cast<int>(n)) throw Error(file, place, "names a bone that does not exist");
    if (bone_has_part[part.bone]++) throw Error(file, place, "is a second rigid part on bone " + std::to_string(part.bone));
    if (part.first_vertex < 0 || part.vertex_count < 1 || part.first_vertex > vertices - part.vertex_count ||
        part.first_face < 0 || part.face_count < 0 || part.first_face > m.F.rows() - part.face_count)
      throw Error(file, place, "its vertex or face range lies outside the mesh");
    for (int j = part.first_vertex; j < part.first_vertex + part.vertex_count; ++j) {
      if (vertex_part[j] >= 0) throw Error(file, place, "overlaps another rigid part");
      vertex_part[j] = static_cast<int>(k);
    }
    std::fill_n(face_part.begin() + part.first_face, part.face_count, static_cast<int>(k));
    // The file moves the part with its node alone, so Kinema's skin must too.
    const int slots = m.skin.influences;
    for (int j = part.first_vertex; j < part.first_vertex + part.vertex_count; ++j) {
      double on_bone = 0.0;
      for (int s = 0; s < slots; ++s)
        if (m.skin.bones()[j * slots + s] == part.bone) on_bone += m.skin.weights[j * slots + s];
      if (!(std::abs(on_bone - 1.0) <= 1e-6))
        throw Error(file, place, "vertex " + std::to_string(j) + " is not weighted fully to the part's bone");
    }
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (vertex_part[m.F(f, c)] != face_part[f])
        throw Error(file, "mesh", "triangle " + std::to_string(f) + " joins a rigid part to another part of the mesh");
  validate_morphs(file, m.morphs, vertices, nullptr);
  // A glTF mesh's targets move that mesh alone, so a set must lie in one part.
  for (std::size_t s = 0; s < m.morphs.size(); ++s) {
    const MorphSet& set = m.morphs[s];
    for (int j = set.first_vertex; j < set.first_vertex + set.vertex_count; ++j)
      if (vertex_part[j] != vertex_part[set.first_vertex])
        throw Error(file, "morph set " + std::to_string(s) + " (" + set.name + ")",
                    "spans a rigid part and another part of the mesh");
  }
  for (const int c : clips)
    if (c >= 0 && c < static_cast<int>(m.clips.size()))
      for (const MorphChannel& channel : m.clips[c].morph_channels)
        if (channel.set < 0 || channel.set >= static_cast<int>(m.morphs.size()) ||
            channel.targets != static_cast<int>(m.morphs[channel.set].targets.size()))
          throw Error(file, "clips[" + std::to_string(c) + "]", "a morph channel does not fit the model's morph targets");
  for (const int c : clips)
    if (c >= 0 && c < static_cast<int>(m.clips.size()))
      for (const MorphTrack& track : m.clips[c].morph_tracks)
        if (track.set < 0 || track.set >= static_cast<int>(m.morphs.size()) || track.target < 0 ||
            track.target >= static_cast<int>(m.morphs[track.set].targets.size()))
          throw Error(file, "clips[" + std::to_string(c) + "]", "a morph track names a target the model does not have");
  if (m.UV.size() != 0 && (m.UV.rows() != vertices || m.UV.cols() != 2 || !m.UV.allFinite()))
    throw Error(file, "mesh", "texture coordinates are not #V×2 finite numbers");
  const int materials = static_cast<int>(m.materials.size()), textures = static_cast<int>(m.textures.size());
  if (!m.face_material.empty() && m.face_material.size() != static_cast<std::size_t>(m.F.rows()))
    throw Error(file, "mesh", "face materials for " + std::to_string(m.face_material.size()) + " triangles, the mesh has " +
                                  std::to_string(m.F.rows()));
  for (const int material : m.face_material)
    if (material < -1 || material >= materials)
      throw Error(file, "mesh", "a triangle names material " + std::to_string(material) + ", which does not exist");
  for (int k = 0; k < materials; ++k) {
    const Material& material = m.materials[k];
    const std::string place = "materials[" + std::to_string(k) + "]";
    const auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
    if (!unit(material.base_colour.minCoeff()) || !unit(material.base_colour.maxCoeff()) || !unit(material.metallic) ||
        !unit(material.roughness))
      throw Error(file, place, "a base colour, metallic or roughness factor outside [0, 1]");
    if (material.base_colour_texture < -1 || material.base_colour_texture >= textures)
      throw Error(file, place, "names texture " + std::to_string(material.base_colour_texture) + ", which does not exist");
    if (material.base_colour_texture >= 0 && m.UV.size() == 0)
      throw Error(file, place, "has a base colour texture, but the mesh has no texture coordinates");
  }
  for (int k = 0; k < textures; ++k) {
    const Texture& t = m.textures[k];
    // Pixels not decoded yet are checked when they are (Texture::rgba), and a
    // glTF source's images are written as they came, never decoded.
    if (t.width < 1 || t.height < 1 || (t.decoded() && t.rgba().size() != std::size_t(t.width) * std::size_t(t.height) * 4))
      throw Error(file, "textures[" + std::to_string(k) + "]", "its pixels do not match its size");
  }
  if (!std::isfinite(fps) || fps < 1.0 || fps > 1000.0)
    throw Error(file, "fps", std::to_string(fps) + " samples per second, outside [1, 1000]");
  std::vector<char> chosen(m.clips.size(), 0);
  for (const int c : clips) {
    const std::string place = "clips[" + std::to_string(c) + "]";
    if (c < 0 || c >= static_cast<int>(m.clips.size()))
      throw Error(file, place, "no such clip (the model has " + std::to_string(m.clips.size()) + ")");
    if (chosen[c]++) throw Error(file, place, "listed twice");
    const Clip& clip = m.clips[c];
    if (!std::isfinite(clip.length) || clip.length < 0) throw Error(file, place, "its length is not a finite duration");
    for (const std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks})
      for (const Track& track : *tracks)
        if (track.bone < 0 || track.bone >= static_cast<int>(n))
          throw Error(file, place, "a track drives bone " + std::to_string(track.bone) + ", which does not exist");
    // Fewer is fine: bones added in Kinema come after the file's and the animation leaves them be.
    if (clip.transforms && clip.transforms->bone_node.size() > n)
      throw Error(file, place, "its transform animation drives " + std::to_string(clip.transforms->bone_node.size()) +
                                   " bones, the model has " + std::to_string(n));
    if (clip.transforms && (clip.transforms->bind.size() != clip.transforms->bone_node.size() ||
                            (!clip.transforms->bone_node.empty() && clip.transforms->evaluation_order.empty())))
      throw Error(file, place, "its transform animation was not prepared (prepare_transform_animation)");
    // The estimate is NaN-safe: garbage times fail the comparison.
    const double estimate = grid_steps(clip, fps) + 1.0 + 2.0 * static_cast<double>(clip_key_times(clip).size());
    if (!(estimate <= static_cast<double>(kMaxExportSamples)))
      throw Error(file, place, "needs more than " + std::to_string(kMaxExportSamples) +
                                   " sample times at this fps (duration " + std::to_string(clip.duration()) + " s)");
  }
}

void GltfExportJob::Run() {
  Validate();
  if (!source.empty()) {
    run_source_export(*this);
    return;
  }
  const Model& m = *model;
  const std::size_t n = m.skeleton.size();
  const std::size_t vertices = static_cast<std::size_t>(m.V.rows());
  Buffer buffer;

  // Which vertices and faces belong to a rigid part (-1: the skinned mesh).
  std::vector<int> vertex_part(vertices, -1), face_part(m.F.rows(), -1);
  for (std::size_t k = 0; k < m.rigid_parts.size(); ++k) {
    const RigidPart& part = m.rigid_parts[k];
    std::fill_n(vertex_part.begin() + part.first_vertex, part.vertex_count, static_cast<int>(k));
    std::fill_n(face_part.begin() + part.first_face, part.face_count, static_cast<int>(k));
  }
  Eigen::MatrixXd N = m.N;
  if (N.size() == 0) per_vertex_normals(m.V, m.F, N);

  // One mesh's geometry: the vertices and faces of one part (-1: the skinned
  // mesh), mapped by `to_node` into the space of the node that carries it.
  // Its triangles are grouped by material, one primitive each, all sharing the
  // vertex attributes. Returns the model index of each vertex written.
  struct FaceGroup {
    int material;  // -1: none
    int indices;   // the accessor of its triangles
  };
  auto add_geometry = [&](int part, const Eigen::Affine3d& to_node, json& attributes, std::vector<FaceGroup>& groups) {
    std::vector<int> local(vertices, -1), written;
    std::vector<float> positions, normals, uvs;
    for (std::size_t j = 0; j < vertices; ++j) {
      if (vertex_part[j] != part) continue;
      local[j] = static_cast<int>(written.size());
      written.push_back(static_cast<int>(j));
      const Eigen::Vector3d p = to_node * Eigen::Vector3d(m.V.row(j).transpose());
      // A zero normal (a vertex on no face) becomes +z, as per_vertex_normals gives it.
      const double length = N.row(j).norm();
      const Eigen::Vector3d normal =
          length > 0.0 ? Eigen::Vector3d(to_node.linear() * N.row(j).transpose() / length) : Eigen::Vector3d::UnitZ();
      for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p(c)));
      for (int c = 0; c < 3; ++c) normals.push_back(static_cast<float>(normal(c)));
      if (m.UV.size() != 0) uvs.insert(uvs.end(), {static_cast<float>(m.UV(j, 0)), static_cast<float>(m.UV(j, 1))});
    }
    std::map<int, std::vector<std::uint32_t>> triangles;  // by material
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      if (face_part[f] != part) continue;
      std::vector<std::uint32_t>& group = triangles[m.face_material.empty() ? -1 : m.face_material[f]];
      for (int c = 0; c < 3; ++c) group.push_back(static_cast<std::uint32_t>(local[m.F(f, c)]));
    }
    if (triangles.empty()) triangles[-1];
    const auto [pmin, pmax] = bounds(positions, 3);
    attributes = {{"POSITION", add_accessor(buffer, positions, kFloat, "VEC3", written.size(), kArrayBuffer, pmin, pmax)},
                  {"NORMAL", add_accessor(buffer, normals, kFloat, "VEC3", written.size(), kArrayBuffer)}};
    if (!uvs.empty()) attributes["TEXCOORD_0"] = add_accessor(buffer, uvs, kFloat, "VEC2", written.size(), kArrayBuffer);
    for (const auto& [material, indices] : triangles)
      groups.push_back({material, add_accessor(buffer, indices, kUnsignedInt, "SCALAR", indices.size(), kElementArrayBuffer)});
    return written;
  };
  auto primitives_json = [](const json& attributes, const json& targets, const std::vector<FaceGroup>& groups) {
    json primitives = json::array();
    for (const FaceGroup& group : groups) {
      json primitive = {{"attributes", attributes}, {"indices", group.indices}, {"mode", 4}};
      if (group.material >= 0) primitive["material"] = group.material;
      if (!targets.empty()) primitive["targets"] = targets;
      primitives.push_back(primitive);
    }
    return primitives;
  };
  // The morph targets of the sets on one part (-1: the skinned mesh), with
  // their deltas mapped by to_node's linear part (a rigid part's rest_T⁻¹, a
  // rotation, so normals map the same way), over the vertices written.
  std::vector<MorphedMesh> morphed_meshes;
  auto add_targets = [&](int part, const Eigen::Affine3d& to_node, const std::vector<int>& written, int node,
                         json& mesh) {
    MorphedMesh morphed;
    morphed.node = node;
    for (std::size_t s = 0; s < m.morphs.size(); ++s)
      if (m.morphs[s].vertex_count > 0 && vertex_part[m.morphs[s].first_vertex] == part)
        morphed.sets.push_back(static_cast<int>(s));
    if (morphed.sets.empty()) return json::array();
    std::vector<int> local(vertices, -1);
    for (std::size_t w = 0; w < written.size(); ++w) local[written[w]] = static_cast<int>(w);
    json targets = json::array(), names = json::array(), weights = json::array();
    for (const int s : morphed.sets) {
      const MorphSet& set = m.morphs[s];
      for (std::size_t t = 0; t < set.targets.size(); ++t) {
        const MorphTarget& target = set.targets[t];
        std::vector<float> positions(3 * written.size(), 0.0f), normals;
        if (target.normal_deltas.rows()) normals.assign(3 * written.size(), 0.0f);
        for (std::size_t k = 0; k < target.vertices.size(); ++k) {
          const int w = local[target.vertices[k]];
          const Eigen::Vector3d dp = to_node.linear() * target.position_deltas.row(k).transpose();
          for (int c = 0; c < 3; ++c) positions[3 * w + c] = static_cast<float>(dp(c));
          if (normals.empty()) continue;
          const Eigen::Vector3d dn = to_node.linear() * target.normal_deltas.row(k).transpose();
          for (int c = 0; c < 3; ++c) normals[3 * w + c] = static_cast<float>(dn(c));
        }
        const auto [dmin, dmax] = bounds(positions, 3);
        json attributes = {{"POSITION", add_accessor(buffer, positions, kFloat, "VEC3", written.size(), kArrayBuffer, dmin, dmax)}};
        if (!normals.empty()) attributes["NORMAL"] = add_accessor(buffer, normals, kFloat, "VEC3", written.size(), kArrayBuffer);
        targets.push_back(attributes);
        names.push_back(target.name);
        weights.push_back(set.default_weights[t]);
        ++morphed.targets;
      }
    }
    mesh["weights"] = weights;
    mesh["extras"] = {{"targetNames", names}};
    morphed_meshes.push_back(morphed);
    return targets;
  };

  // The skinned mesh, when any vertex is not in a rigid part.
  json meshes = json::array();
  const bool skinned = static_cast<std::size_t>(std::count(vertex_part.begin(), vertex_part.end(), -1)) > 0;
  // Influences as glTF wants them (negatives clamped, four per set); the
  // identity slot (bone == n) is the root joint n.
  std::vector<std::uint16_t> influence_bones;
  std::vector<float> influence_weights;
  int slots = 0;
  WeightClamp weight_clamp;
  gltf_influences(m, influence_bones, influence_weights, slots, weight_clamp);
  bool needs_root_joint = false;
  if (skinned) {
    json attributes;
    std::vector<FaceGroup> groups;
    const std::vector<int> written = add_geometry(-1, Eigen::Affine3d::Identity(), attributes, groups);
    for (const int j : written)
      for (int k = 0; k < slots; ++k)
        needs_root_joint |= influence_bones[j * slots + k] == n && influence_weights[j * slots + k] > 0.0f;
    for (int set = 0; 4 * set < slots; ++set) {
      std::vector<std::uint16_t> joints(4 * written.size(), 0);
      std::vector<float> weights(4 * written.size(), 0.0f);
      for (std::size_t w = 0; w < written.size(); ++w)
        for (int c = 0; c < 4; ++c) {
          joints[4 * w + c] = influence_bones[written[w] * slots + 4 * set + c];
          weights[4 * w + c] = influence_weights[written[w] * slots + 4 * set + c];
        }
      const std::string suffix = "_" + std::to_string(set);
      attributes["JOINTS" + suffix] = add_accessor(buffer, joints, kUnsignedShort, "VEC4", written.size(), kArrayBuffer);
      attributes["WEIGHTS" + suffix] = add_accessor(buffer, weights, kFloat, "VEC4", written.size(), kArrayBuffer);
    }
    // A mesh of one morph set keeps that set's name, which --morph and the editor know it by.
    json mesh = {{"name", "mesh"}};
    const json targets = add_targets(-1, Eigen::Affine3d::Identity(), written, static_cast<int>(n + 1), mesh);
    if (!morphed_meshes.empty() && morphed_meshes.back().sets.size() == 1)
      mesh["name"] = m.morphs[morphed_meshes.back().sets.front()].name;
    mesh["primitives"] = primitives_json(attributes, targets, groups);
    meshes.push_back(mesh);
  }
  // Each rigid part on its bone's joint node, in that node's space (G_i = T_i ·
  // rest_T_i at rest is rest_T_i, so the points are rest_T_i⁻¹ · V).
  std::vector<int> bone_mesh(n, -1);
  for (std::size_t k = 0; k < m.rigid_parts.size(); ++k) {
    const int bone = m.rigid_parts[k].bone;
    json attributes;
    std::vector<FaceGroup> groups;
    const Eigen::Affine3d to_node = m.skeleton[bone].rest_T.inverse();
    const std::vector<int> written = add_geometry(static_cast<int>(k), to_node, attributes, groups);
    json mesh = {{"name", m.skeleton[bone].name}};
    const json targets = add_targets(static_cast<int>(k), to_node, written, bone, mesh);
    mesh["primitives"] = primitives_json(attributes, targets, groups);
    bone_mesh[bone] = static_cast<int>(meshes.size());
    meshes.push_back(mesh);
  }

  // Skin: IBM_i = rest_T_i⁻¹, column-major.
  const std::size_t joint_count = n + (needs_root_joint ? 1 : 0);
  std::vector<float> inverse_binds;
  json joints = json::array();
  for (std::size_t i = 0; i < joint_count; ++i) {
    const Eigen::Matrix4d ibm = i < n ? m.skeleton[i].rest_T.inverse().matrix() : Eigen::Matrix4d::Identity();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) inverse_binds.push_back(static_cast<float>(ibm(r, c)));
    joints.push_back(i);
  }
  const int ibm_accessor = add_accessor(buffer, inverse_binds, kFloat, "MAT4", joint_count, 0);

  // Nodes: bones at their pose without a clip, the root, the mesh.
  Skeleton posed;
  Transforms T;
  pose_at(m, -1, 0.0, posed, T);
  std::vector<LocalTRS> rest;
  joint_locals(m.skeleton, T, rest);
  json nodes = json::array();
  std::vector<json> children(n + 1, json::array());
  for (std::size_t i = 0; i < n; ++i) {
    const int parent = m.skeleton[i].parent;
    children[parent < 0 ? n : static_cast<std::size_t>(parent)].push_back(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    json node = {{"name", m.skeleton[i].name.empty() ? "bone" + std::to_string(i) : m.skeleton[i].name},
                 {"translation", vector_json(rest[i].translation)},
                 {"rotation", quaternion_json(rest[i].rotation)}};
    if ((rest[i].scale - Eigen::Vector3d::Ones()).norm() > kSameScale) node["scale"] = vector_json(rest[i].scale);
    if (!children[i].empty()) node["children"] = children[i];
    const json limits = limits_json(m.skeleton[i]);
    if (!limits.empty()) node["extras"] = {{"kinema", {{"limits", limits}}}};
    if (bone_mesh[i] >= 0) node["mesh"] = bone_mesh[i];
    nodes.push_back(node);
  }
  nodes.push_back({{"name", "kinema_root"}, {"children", children[n]}});
  if (skinned) nodes.push_back({{"name", "mesh"}, {"mesh", 0}, {"skin", 0}});

  json scene = {{"nodes", skinned ? json::array({n, n + 1}) : json::array({n})}};
  if (!m.ik_targets.empty()) {
    json targets = json::array();
    for (const IkTarget& t : m.ik_targets)
      targets.push_back({{"bone", t.bone}, {"position", vector_json(t.position)}, {"pinned", t.pinned}});
    scene["extras"] = {{"kinema", {{"ik_targets", targets}}}};
  }

  json animations = json::array();
  std::size_t sample_count = 0;
  for (const int c : clips) sample_count += add_animation(m, c, fps, rest, morphed_meshes, buffer, animations);

  // Materials, and each texture with its own sampler and its image as PNG
  // (lossless, so the pixels come back exactly) in a buffer view.
  json materials = json::array(), textures = json::array(), samplers = json::array(), images = json::array();
  for (const Material& material : m.materials) materials.push_back(material_json(material));
  for (std::size_t t = 0; t < m.textures.size(); ++t) {
    const Texture& texture = m.textures[t];
    const std::string png = encode_png(texture.width, texture.height, texture.rgba());
    images.push_back({{"bufferView", add_view(buffer, png.data(), png.size(), 0)}, {"mimeType", "image/png"}});
    samplers.push_back(sampler_json(texture));
    textures.push_back({{"sampler", t}, {"source", t}});
  }

  while (buffer.bin.size() % 4) buffer.bin.push_back('\0');
  json document = {
      {"asset", {{"version", "2.0"}, {"generator", "Kinema"}}},
      {"scene", 0},
      {"scenes", json::array({scene})},
      {"nodes", nodes},
      {"meshes", meshes},
      {"skins", json::array({{{"joints", joints}, {"inverseBindMatrices", ibm_accessor}, {"skeleton", n}}})},
      {"accessors", buffer.accessors},
      {"bufferViews", buffer.views},
  };
  if (!animations.empty()) document["animations"] = animations;
  if (!materials.empty()) document["materials"] = materials;
  if (!textures.empty()) {
    document["textures"] = textures;
    document["samplers"] = samplers;
    document["images"] = images;
  }
  bytes = file_bytes(std::move(document), std::move(buffer.bin), binary, compression);
  samples = sample_count;
  clamp = weight_clamp;
  left_out = m.unkept;
}

GltfExportJob export_gltf(const Model& model, const std::vector<int>& clips, double fps, const std::string& path,
                          const std::string& source, GltfCompression compression) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  GltfExportJob job;
  job.model = &model;
  job.clips = clips;
  job.fps = fps;
  job.binary = extension == ".glb";
  job.source = source;
  job.compression = compression;
  job.Run();
  write_file_atomically(path, job.bytes);
  job.bytes.clear();
  return job;
}

std::string gltf_export_source(const Model& model, const std::string& rig) {
  if (model.format != "gltf" || model.skeleton_edited) return "";
  return rig.empty() ? model.path : rig;
}

}  // namespace kinema

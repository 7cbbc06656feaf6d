#include "kinema/offline/export_gltf_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinema/offline/export_gltf.h"
#include "kinema/offline/gltf_meshopt_encode.h"
#include "kinema/runtime/bounding_box_diagonal.h"
#include "kinema/runtime/pose_at.h"

namespace kinema::gltf_export {

namespace {

void append_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

// The weights of a mesh's targets, set after set, at time t of a clip.
std::vector<double> mesh_weights_at(const Model& model, const Clip& clip, const MorphedMesh& mesh, double t) {
  MorphWeights weights = default_morph_weights(model.morphs);
  apply_clip_morphs(clip, t, weights);
  std::vector<double> out;
  for (const int s : mesh.sets) out.insert(out.end(), weights[s].begin(), weights[s].end());
  return out;
}

const char* sampler_name(TransformChannel::Sampler sampler) {
  switch (sampler) {
    case TransformChannel::Sampler::Step: return "STEP";
    case TransformChannel::Sampler::Linear: return "LINEAR";
    case TransformChannel::Sampler::CubicSpline: return "CUBICSPLINE";
  }
  return "LINEAR";
}

// The times at which a morph track's LINEAR samples follow its interpolation.
void add_morph_track_times(const MorphTrack& track, double fps, std::vector<float>& times) {
  for (std::size_t k = 0; k < track.keys.size(); ++k) {
    const float t = static_cast<float>(track.keys[k].first);
    times.push_back(t);
    if (track.interpolation == Interpolation::Step && k > 0)
      times.push_back(std::nextafter(t, -std::numeric_limits<float>::infinity()));
  }
  if (track.interpolation != Interpolation::CatmullRom) return;
  const double first = track.keys.front().first, last = track.keys.back().first;
  for (double k = std::ceil(first * fps); k / fps < last; ++k) times.push_back(static_cast<float>(k / fps));
}

}  // namespace

// A buffer view of `size` bytes appended at a 4-byte boundary.
int add_view(Buffer& buffer, const char* data, std::size_t size, int target) {
  while (buffer.bin.size() % 4) buffer.bin.push_back('\0');
  json view = {{"buffer", buffer.index}, {"byteOffset", buffer.bin.size()}, {"byteLength", size}};
  if (target) view["target"] = target;
  buffer.bin.append(data, size);
  buffer.views.push_back(view);
  return buffer.first_view + static_cast<int>(buffer.views.size()) - 1;
}

// Per-component bounds of `width`-wide float elements, exactly as stored.
std::pair<json, json> bounds(const std::vector<float>& values, int width) {
  std::vector<float> lo(width, std::numeric_limits<float>::infinity()), hi(width, -std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < values.size(); ++k) {
    lo[k % width] = std::min(lo[k % width], values[k]);
    hi[k % width] = std::max(hi[k % width], values[k]);
  }
  json min = json::array(), max = json::array();
  for (int c = 0; c < width; ++c) min.push_back(double(lo[c])), max.push_back(double(hi[c]));
  return {min, max};
}

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out.push_back(k <= n ? alphabet[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

std::string file_bytes(json document, std::string bin, bool binary, GltfCompression compression) {
  if (compression == GltfCompression::Meshopt && !bin.empty()) {
    compress_meshopt(document, bin);
  } else if (!bin.empty()) {
    document["buffers"] = json::array({{{"byteLength", bin.size()}}});
  } else {
    document.erase("buffers");
  }
  if (!binary && !bin.empty()) document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
  return binary ? glb(document.dump(), std::move(bin)) : document.dump(1) + "\n";
}

std::string glb(std::string json_text, std::string bin) {
  while (json_text.size() % 4) json_text.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string out = "glTF";
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + json_text.size() + 8 + bin.size()));
  append_u32(out, static_cast<std::uint32_t>(json_text.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += json_text;
  append_u32(out, static_cast<std::uint32_t>(bin.size()));
  append_u32(out, 0x004E4942u);  // "BIN\0"
  out += bin;
  return out;
}

double quaternion_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

// Key times of a clip and whether each belongs to a stepped track or channel.
std::vector<std::pair<double, bool>> clip_key_times(const Clip& clip) {
  std::vector<std::pair<double, bool>> keys;
  for (const std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks})
    for (const Track& track : *tracks)
      for (const Keyframe& key : track.keys) keys.push_back({key.first, track.interpolation == Interpolation::Step});
  if (clip.transforms)
    for (const TransformChannel& channel : clip.transforms->channels)
      for (const double t : channel.times) keys.push_back({t, channel.sampler == TransformChannel::Sampler::Step});
  return keys;
}

double grid_steps(const Clip& clip, double fps) { return std::ceil((clip.end() - clip.start()) * fps - 1e-9); }

// Every key time, a uniform grid of at least fps per second, and the float just
// before each stepped key; as floats (what the file stores), sorted, unique.
std::vector<float> sample_times(const Clip& clip, double fps) {
  const double start = clip.start(), end = clip.end();
  const std::size_t steps = static_cast<std::size_t>(std::max(1.0, grid_steps(clip, fps)));
  std::vector<float> times;
  for (std::size_t k = 0; k <= steps; ++k) times.push_back(static_cast<float>(start + (end - start) * k / steps));
  for (const auto& [t, stepped] : clip_key_times(clip)) {
    times.push_back(static_cast<float>(t));
    if (stepped) times.push_back(std::nextafter(static_cast<float>(t), -std::numeric_limits<float>::infinity()));
  }
  const float first = static_cast<float>(start);
  times.erase(std::remove_if(times.begin(), times.end(), [&](float t) { return t < first; }), times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// What glTF LINEAR playback gives a fraction s of the way from sample a to b.
std::vector<LocalTRS> interpolate(const std::vector<LocalTRS>& a, const std::vector<LocalTRS>& b, double s) {
  std::vector<LocalTRS> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    out[i] = {a[i].translation + s * (b[i].translation - a[i].translation), a[i].rotation.slerp(s, b[i].rotation),
              a[i].scale + s * (b[i].scale - a[i].scale)};
  return out;
}

double model_size(const Eigen::MatrixXd& V) {
  const double diagonal = bounding_box_diagonal(V);
  return diagonal > 0.0 ? diagonal : 1.0;
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// A bone's finite limits, one entry per limited angle; a free side is left
// out (JSON has no infinity, and glTF readers may drop nulls from arrays).
json limits_json(const Bone& bone) {
  json out = json::array();
  for (int c = 0; c < 3; ++c) {
    json axis = {{"axis", c}};
    if (std::isfinite(bone.xzx_min[c])) axis["min"] = bone.xzx_min[c];
    if (std::isfinite(bone.xzx_max[c])) axis["max"] = bone.xzx_max[c];
    if (axis.size() > 1) out.push_back(axis);
  }
  return out;
}

json quaternion_json(const Eigen::Quaterniond& q) { return json::array({q.x(), q.y(), q.z(), q.w()}); }

void add_weights_channels(const Model& model, const Clip& clip, const std::vector<MorphedMesh>& meshes,
                          const std::vector<float>& bone_times, double fps, Buffer& buffer, json& samplers,
                          json& channels) {
  for (const MorphedMesh& mesh : meshes) {
    auto on_mesh = [&](int set) { return std::find(mesh.sets.begin(), mesh.sets.end(), set) != mesh.sets.end(); };
    std::vector<const MorphChannel*> animating;
    for (const MorphChannel& channel : clip.morph_channels)
      if (on_mesh(channel.set)) animating.push_back(&channel);
    std::vector<const MorphTrack*> keyed;
    for (const MorphTrack& track : clip.morph_tracks)
      if (on_mesh(track.set) && !track.keys.empty()) keyed.push_back(&track);
    if (animating.empty() && keyed.empty()) continue;
    std::vector<float> times, values;
    const char* interpolation = "LINEAR";
    if (mesh.sets.size() == 1 && keyed.empty()) {
      const MorphChannel& channel = *animating.front();
      times.assign(channel.times.begin(), channel.times.end());
      values.assign(channel.values.begin(), channel.values.end());
      interpolation = sampler_name(channel.sampler);
    } else {
      times = bone_times;
      for (const MorphChannel* channel : animating) times.insert(times.end(), channel->times.begin(), channel->times.end());
      for (const MorphTrack* track : keyed) add_morph_track_times(*track, fps, times);
      std::sort(times.begin(), times.end());
      times.erase(std::unique(times.begin(), times.end()), times.end());
      for (const float t : times)
        for (const double w : mesh_weights_at(model, clip, mesh, t)) values.push_back(static_cast<float>(w));
    }
    const auto [tmin, tmax] = bounds(times, 1);
    const int input = add_accessor(buffer, times, kFloat, "SCALAR", times.size(), 0, tmin, tmax);
    const int output = add_accessor(buffer, values, kFloat, "SCALAR", values.size(), 0);
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", interpolation}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", mesh.node}, {"path", "weights"}}}});
  }
}

LocalTRS local_trs(const Eigen::Affine3d& local) {
  Eigen::Matrix3d rotation, scaling;
  local.computeRotationScaling(&rotation, &scaling);
  return {local.translation(), Eigen::Quaterniond(rotation).normalized(), scaling.diagonal()};
}

Eigen::Affine3d affine(const LocalTRS& L) {
  return Eigen::Translation3d(L.translation) * L.rotation * Eigen::Scaling(L.scale);
}

std::vector<Sample> refined_samples(const std::vector<float>& times, const std::function<Sample(float)>& sample_at,
                                    const std::function<double(const std::vector<LocalTRS>& played,
                                                               const Sample& exact)>& stray) {
  std::vector<Sample> out;
  std::function<void(const Sample&, const Sample&, int)> refine = [&](const Sample& a, const Sample& b, int depth) {
    if (depth == kMaxRefinements || out.size() >= kMaxExportSamples) return;
    const float mid = static_cast<float>(0.5 * (double(a.t) + double(b.t)));
    if (!(mid > a.t && mid < b.t)) return;
    const Sample m = sample_at(mid);
    const double s = (double(mid) - a.t) / (double(b.t) - a.t);
    if (stray(interpolate(a.locals, b.locals, s), m) <= kRefineTolerance) return;
    refine(a, m, depth + 1);
    out.push_back(m);
    refine(m, b, depth + 1);
  };
  for (const float t : times) {
    Sample next = sample_at(t);
    if (!out.empty()) {
      const Sample previous = out.back();
      refine(previous, next, 0);
    }
    out.push_back(std::move(next));
  }
  return out;
}

void add_node_channels(const std::vector<Sample>& samples, std::size_t k, int node, const LocalTRS& rest,
                       double size, bool always_rotation, int input, Buffer& buffer, json& samplers, json& channels) {
  const std::size_t count = samples.size();
  auto add_channel = [&](const char* path, const std::vector<float>& values, const char* type) {
    const int output = add_accessor(buffer, values, kFloat, type, count, 0);
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  bool moves_t = false, moves_r = false, moves_s = false;
  for (const Sample& sample : samples) {
    const LocalTRS& L = sample.locals[k];
    moves_t |= (L.translation - rest.translation).norm() > kSameTranslation * size;
    moves_r |= quaternion_distance(L.rotation, rest.rotation) > kSameRotation;
    moves_s |= (L.scale - rest.scale).norm() > kSameScale;
  }
  std::vector<float> translations, scales, rotations;
  Eigen::Quaterniond previous = samples.front().locals[k].rotation;
  for (const Sample& sample : samples) {
    const LocalTRS& L = sample.locals[k];
    for (int c = 0; c < 3; ++c) {
      translations.push_back(static_cast<float>(L.translation(c)));
      scales.push_back(static_cast<float>(L.scale(c)));
    }
    Eigen::Quaterniond q = L.rotation;
    if (q.coeffs().dot(previous.coeffs()) < 0.0) q.coeffs() = -q.coeffs();
    previous = q;
    for (int c = 0; c < 4; ++c) rotations.push_back(static_cast<float>(q.coeffs()(c)));  // x y z w
  }
  if (moves_t) add_channel("translation", translations, "VEC3");
  if (moves_s) add_channel("scale", scales, "VEC3");
  if (moves_r || always_rotation) add_channel("rotation", rotations, "VEC4");
}

}  // namespace kinema::gltf_export

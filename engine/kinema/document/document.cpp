#include "kinema/document/document.h"

#include <algorithm>
#include <cmath>

#include "kinema/runtime/forward_kinematics.h"

namespace kinema {

namespace {

bool same_bits(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

bool same_bone(const Bone& a, const Bone& b) {
  return a.name == b.name && a.parent == b.parent && a.weight_index == b.weight_index &&
         a.rest_T.matrix() == b.rest_T.matrix() && a.length == b.length && same(a.xzx, b.xzx) &&
         same(a.xzx_min, b.xzx_min) && same(a.xzx_max, b.xzx_max) && a.motion.matrix() == b.motion.matrix();
}

bool same_track(const Track& a, const Track& b) {
  if (a.bone != b.bone || a.interpolation != b.interpolation || a.keys.size() != b.keys.size()) return false;
  for (std::size_t k = 0; k < a.keys.size(); ++k)
    if (a.keys[k].first != b.keys[k].first || !same(a.keys[k].second, b.keys[k].second)) return false;
  return true;
}

bool same_morph_track(const MorphTrack& a, const MorphTrack& b) {
  if (a.set != b.set || a.target != b.target || a.interpolation != b.interpolation || a.keys.size() != b.keys.size())
    return false;
  for (std::size_t k = 0; k < a.keys.size(); ++k)
    if (a.keys[k].first != b.keys[k].first || !same_bits(a.keys[k].second, b.keys[k].second)) return false;
  return true;
}

bool same_weights(const MorphWeights& a, const MorphWeights& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t s = 0; s < a.size(); ++s) {
    if (a[s].size() != b[s].size()) return false;
    for (std::size_t t = 0; t < a[s].size(); ++t)
      if (!same_bits(a[s][t], b[s][t])) return false;
  }
  return true;
}

bool same_markers(const std::vector<Marker>& a, const std::vector<Marker>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].time != b[i].time) return false;
  return true;
}

bool same_clip(const DocumentClip& a, const DocumentClip& b) {
  if (a.name != b.name || a.length != b.length || a.source != b.source || a.tracks.size() != b.tracks.size() ||
      a.morph_tracks.size() != b.morph_tracks.size() || a.translation_tracks.size() != b.translation_tracks.size())
    return false;
  if (a.preview.on != b.preview.on || a.preview.start != b.preview.start || a.preview.end != b.preview.end ||
      !same_markers(a.markers, b.markers))
    return false;
  for (std::size_t i = 0; i < a.tracks.size(); ++i)
    if (!same_track(a.tracks[i], b.tracks[i])) return false;
  for (std::size_t i = 0; i < a.morph_tracks.size(); ++i)
    if (!same_morph_track(a.morph_tracks[i], b.morph_tracks[i])) return false;
  for (std::size_t i = 0; i < a.translation_tracks.size(); ++i)
    if (!same_track(a.translation_tracks[i], b.translation_tracks[i])) return false;
  if (a.retargeted.has_value() != b.retargeted.has_value()) return false;
  return !a.retargeted || (a.retargeted->source == b.retargeted->source && a.retargeted->clip == b.retargeted->clip &&
                           a.retargeted->bones == b.retargeted->bones);
}

bool same_target(const IkTarget& a, const IkTarget& b) {
  return a.bone == b.bone && same(a.position, b.position) && a.pinned == b.pinned && a.oriented == b.oriented &&
         (a.orientation.array() == b.orientation.array()).all() && a.has_pole == b.has_pole &&
         same(a.pole, b.pole) && a.chain == b.chain && a.position_weight == b.position_weight &&
         a.rotation_weight == b.rotation_weight;
}

constexpr double kDegrees = M_PI / 180.0;

}  // namespace

bool operator==(const DocumentState& a, const DocumentState& b) {
  if (a.skeleton.size() != b.skeleton.size() || a.posed != b.posed || a.clips.size() != b.clips.size() ||
      a.current != b.current || a.targets.size() != b.targets.size() || a.morph_posed != b.morph_posed ||
      !same_weights(a.morph_weights, b.morph_weights))
    return false;
  for (std::size_t i = 0; i < a.skeleton.size(); ++i)
    if (!same_bone(a.skeleton[i], b.skeleton[i])) return false;
  for (std::size_t i = 0; i < a.clips.size(); ++i)
    if (!same_clip(a.clips[i], b.clips[i])) return false;
  for (std::size_t i = 0; i < a.targets.size(); ++i)
    if (!same_target(a.targets[i], b.targets[i])) return false;
  if (!a.rig_bones != !b.rig_bones) return false;
  if (a.rig_bones && (a.rig_bones->deleted != b.rig_bones->deleted || a.rig_bones->document_bone != b.rig_bones->document_bone))
    return false;
  if (!a.weights || !b.weights) return a.weights == b.weights;
  return a.weights->same_as(*b.weights);
}

void frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Camera& camera) {
  camera.target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-6);
  camera.distance = 1.2 * radius / std::sin(0.5 * camera.fov * kDegrees);
}

Document make_document(std::shared_ptr<const Model> rig) {
  Document doc;
  doc.rig = std::move(rig);
  doc.state.skeleton = doc.rig->skeleton;
  doc.state.posed.assign(doc.state.skeleton.size(), 0);
  doc.state.morph_weights = default_morph_weights(doc.rig->morphs);
  for (const std::vector<double>& set : doc.state.morph_weights) doc.state.morph_posed.emplace_back(set.size(), 0);
  for (std::size_t k = 0; k < doc.rig->clips.size(); ++k) {
    const Clip& clip = doc.rig->clips[k];
    DocumentClip authored;
    authored.name = clip.name.empty() ? "clip " + std::to_string(k) : clip.name;
    for (const Track& track : clip.tracks)
      if (!track.keys.empty()) authored.tracks.push_back(track);
    for (const Track& track : clip.translation_tracks)
      if (!track.keys.empty()) authored.translation_tracks.push_back(track);
    const auto by_bone = [](const Track& a, const Track& b) { return a.bone < b.bone; };
    std::sort(authored.tracks.begin(), authored.tracks.end(), by_bone);
    std::sort(authored.translation_tracks.begin(), authored.translation_tracks.end(), by_bone);
    if (clip.transforms) authored.source = static_cast<int>(k);
    // Clips play from 0: a glTF clip whose keys start later holds its first pose until then.
    if (clip.end() > 0) authored.length = clip.end();
    doc.state.clips.push_back(std::move(authored));
  }
  if (doc.state.clips.empty()) doc.state.clips.push_back({"clip", 1.0, {}, -1, {}, {}});
  doc.state.targets = doc.rig->ik_targets;
  if (doc.rig->V.rows() > 0) {
    const Eigen::Vector3d lo = doc.rig->V.colwise().minCoeff(), hi = doc.rig->V.colwise().maxCoeff();
    frame_box(lo, hi, doc.camera);
  }
  return doc;
}

const Track* find_track(const DocumentState& state, int bone) {
  for (const Track& track : state.clip().tracks)
    if (track.bone == bone) return &track;
  return nullptr;
}

const MorphTrack* find_morph_track(const DocumentState& state, int set, int target) {
  for (const MorphTrack& track : state.clip().morph_tracks)
    if (track.set == set && track.target == target) return &track;
  return nullptr;
}

Clip engine_clip(const Document& doc, int k) {
  const DocumentClip& authored = doc.state.clips.at(k);
  Clip clip;
  clip.name = authored.name;
  clip.tracks = authored.tracks;
  clip.morph_tracks = authored.morph_tracks;
  clip.translation_tracks = authored.translation_tracks;
  clip.length = authored.length;
  if (authored.source >= 0) {
    const Clip& source = doc.rig->clips.at(authored.source);
    clip.transforms = source_animation(doc, k);
    clip.morph_channels = source.morph_channels;
  }
  return clip;
}

MorphWeights animate_morphs_at(const Document& doc, const Clip& clip, double t) {
  MorphWeights weights = doc.state.morph_weights;
  apply_clip_morphs(clip, t, weights);
  // Targets the user set since they were keyed show the user's weights.
  for (std::size_t s = 0; s < weights.size(); ++s)
    for (std::size_t i = 0; i < weights[s].size(); ++i)
      if (doc.state.morph_posed[s][i]) weights[s][i] = doc.state.morph_weights[s][i];
  return weights;
}

MorphWeights shown_morph_weights(const Document& doc) {
  return animate_morphs_at(doc, engine_clip(doc, doc.state.current), doc.time);
}

void animate_skeleton(const Document& doc, Skeleton& skeleton) {
  animate_skeleton_at(doc, engine_clip(doc, doc.state.current), doc.time, skeleton);
}

void animate_skeleton_at(const Document& doc, const Clip& clip, double t, Skeleton& skeleton) {
  skeleton = doc.state.skeleton;
  apply_clip(clip, t, skeleton);
  // Bones the user posed since they were keyed show the user's angles.
  for (std::size_t i = 0; i < skeleton.size(); ++i)
    if (doc.state.posed[i]) skeleton[i].xzx = doc.state.skeleton[i].xzx;
}

void shown_pose(const Document& doc, Skeleton& skeleton, Transforms& T) {
  animate_skeleton(doc, skeleton);
  forward_kinematics(skeleton, T);
}

double timeline_length(const Document& doc) { return doc.state.clip().length; }

void playback_range(const Document& doc, double& start, double& end) {
  const DocumentClip& clip = doc.state.clip();
  start = clip.preview.on ? clip.preview.start : 0.0;
  end = clip.preview.on ? clip.preview.end : clip.length;
}

double advance_playhead(const Document& doc, double dt, bool& still_playing) {
  double start = 0, end = 0;
  playback_range(doc, start, end);
  const double span = end - start;
  double t = doc.time + dt * doc.speed;
  still_playing = true;
  if (span <= 0) {
    still_playing = false;
    return start;
  }
  // Set while playing, a range may leave the playhead outside: it enters where play enters it.
  if (doc.time < start || doc.time > end) return doc.speed < 0 ? end : start;
  if (doc.loop) {
    t = start + std::fmod(t - start, span);
    if (t < start) t += span;
    return t;
  }
  if (t >= end || t <= start) still_playing = false;
  return std::clamp(t, start, end);
}

}  // namespace kinema

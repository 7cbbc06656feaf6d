#include "editor/document.h"

#include <algorithm>
#include <cmath>

#include "editor/camera.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/transform_animation.h"

namespace kinema::editor {

namespace {

bool same_bits(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

bool same_bone(const Bone& a, const Bone& b) {
  return a.name == b.name && a.parent == b.parent && a.weight_index == b.weight_index &&
         a.rest_T.matrix() == b.rest_T.matrix() && a.length == b.length && same(a.xzx, b.xzx) &&
         same(a.xzx_min, b.xzx_min) && same(a.xzx_max, b.xzx_max);
}

bool same_track(const Track& a, const Track& b) {
  if (a.bone != b.bone || a.interpolation != b.interpolation || a.keys.size() != b.keys.size()) return false;
  for (std::size_t k = 0; k < a.keys.size(); ++k)
    if (a.keys[k].first != b.keys[k].first || !same(a.keys[k].second, b.keys[k].second)) return false;
  return true;
}

}  // namespace

bool operator==(const DocumentState& a, const DocumentState& b) {
  if (a.skeleton.size() != b.skeleton.size() || a.posed != b.posed || a.tracks.size() != b.tracks.size() ||
      a.clip_length != b.clip_length || a.targets.size() != b.targets.size())
    return false;
  for (std::size_t i = 0; i < a.skeleton.size(); ++i)
    if (!same_bone(a.skeleton[i], b.skeleton[i])) return false;
  for (std::size_t i = 0; i < a.tracks.size(); ++i)
    if (!same_track(a.tracks[i], b.tracks[i])) return false;
  for (std::size_t i = 0; i < a.targets.size(); ++i)
    if (a.targets[i].bone != b.targets[i].bone || !same(a.targets[i].position, b.targets[i].position) ||
        a.targets[i].pinned != b.targets[i].pinned)
      return false;
  return true;
}

Document make_document(std::shared_ptr<const Model> rig) {
  Document doc;
  doc.rig = std::move(rig);
  doc.state.skeleton = doc.rig->skeleton;
  doc.state.posed.assign(doc.state.skeleton.size(), 0);
  for (const Clip& clip : doc.rig->clips) {
    if (clip.transforms || clip.tracks.empty()) continue;
    for (const Track& track : clip.tracks)
      if (!track.keys.empty()) doc.state.tracks.push_back(track);
    std::sort(doc.state.tracks.begin(), doc.state.tracks.end(),
              [](const Track& a, const Track& b) { return a.bone < b.bone; });
    if (clip.end() > 0) doc.state.clip_length = clip.end();
    break;
  }
  if (doc.rig->V.rows() > 0) {
    const Eigen::Vector3d lo = doc.rig->V.colwise().minCoeff(), hi = doc.rig->V.colwise().maxCoeff();
    frame_box(lo, hi, doc.camera);
  }
  return doc;
}

const Track* find_track(const DocumentState& state, int bone) {
  for (const Track& track : state.tracks)
    if (track.bone == bone) return &track;
  return nullptr;
}

bool animate_skeleton(const Document& doc, Skeleton& skeleton, Transforms& T) {
  skeleton = doc.state.skeleton;
  if (doc.playback_clip >= 0 && doc.playback_clip < static_cast<int>(doc.rig->clips.size()) &&
      doc.rig->clips[doc.playback_clip].transforms) {
    sample_transform_animation(*doc.rig->clips[doc.playback_clip].transforms, doc.time, T);
    return false;
  }
  for (const Track& track : doc.state.tracks)
    if (!track.keys.empty() && !doc.state.posed[track.bone]) skeleton[track.bone].xzx = sample_track(track, doc.time);
  return true;
}

void shown_pose(const Document& doc, Skeleton& skeleton, Transforms& T) {
  if (animate_skeleton(doc, skeleton, T)) forward_kinematics(skeleton, T);
}

Clip keys_as_clip(const DocumentState& state) {
  Clip clip;
  clip.name = "keys";
  clip.tracks = state.tracks;
  return clip;
}

double timeline_length(const Document& doc) {
  if (doc.playback_clip >= 0 && doc.playback_clip < static_cast<int>(doc.rig->clips.size()) &&
      doc.rig->clips[doc.playback_clip].transforms)
    return doc.rig->clips[doc.playback_clip].end();
  return doc.state.clip_length;
}

double advance_playhead(const Document& doc, double dt, bool& still_playing) {
  const double length = timeline_length(doc);
  double t = doc.time + dt * doc.speed;
  still_playing = true;
  if (length <= 0) {
    still_playing = false;
    return 0.0;
  }
  if (doc.loop) {
    t = std::fmod(t, length);
    if (t < 0) t += length;
    return t;
  }
  if (t >= length || t <= 0) still_playing = false;
  return std::clamp(t, 0.0, length);
}

}  // namespace kinema::editor

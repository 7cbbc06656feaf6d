#include "kinema/document/commands.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinema/document/command_checks.h"
#include "kinema/runtime/error.h"

namespace kinema {

void History::execute(DocumentState& state, const Command& command) {
  const bool merge = open_gesture_ && !command.merge_key.empty() && !done_.empty() &&
                     done_.back().command.merge_key == command.merge_key;
  DocumentState trial = merge ? done_.back().before : state;
  command.apply(trial);  // throws before anything below changes
  if (merge) {
    done_.back().command = command;
    done_.back().after = trial;
    done_.back().id = next_id_++;
  } else {
    Entry entry;
    entry.command = command;
    entry.before = state;
    entry.after = trial;
    entry.id = next_id_++;
    done_.push_back(std::move(entry));
  }
  undone_.clear();
  state = std::move(trial);
  open_gesture_ = !command.merge_key.empty();
}

bool History::undo(DocumentState& state) {
  if (done_.empty()) return false;
  state = done_.back().before;
  undone_.push_back(std::move(done_.back()));
  done_.pop_back();
  open_gesture_ = false;
  return true;
}

bool History::redo(DocumentState& state) {
  if (undone_.empty()) return false;
  state = undone_.back().after;
  done_.push_back(std::move(undone_.back()));
  undone_.pop_back();
  open_gesture_ = false;
  return true;
}

namespace command_checks {

void reject(const std::string& command, const std::string& problem) { throw Error("edit", command, problem); }

void check_bone(const DocumentState& s, int bone, const std::string& command) {
  if (bone < 0 || bone >= static_cast<int>(s.skeleton.size()))
    reject(command, "bone " + std::to_string(bone) + " does not exist (the skeleton has " +
                        std::to_string(s.skeleton.size()) + " bones)");
}

}  // namespace command_checks

namespace {

using command_checks::check_bone;
using command_checks::reject;

void check_finite(const Eigen::Vector3d& v, const std::string& command, const std::string& what) {
  if (!v.allFinite()) reject(command, what + " must be finite numbers");
}

Eigen::Vector3d clamped(const Bone& bone, const Eigen::Vector3d& xzx) {
  return xzx.cwiseMax(bone.xzx_min).cwiseMin(bone.xzx_max);
}

Track* track_of(DocumentState& s, int bone) {
  for (Track& track : s.clip().tracks)
    if (track.bone == bone) return &track;
  return nullptr;
}

Track& track_for(DocumentState& s, int bone) {
  if (Track* t = track_of(s, bone)) return *t;
  Track track;
  track.bone = bone;
  std::vector<Track>& tracks = s.clip().tracks;
  auto at = std::find_if(tracks.begin(), tracks.end(), [&](const Track& t) { return t.bone > bone; });
  return *tracks.insert(at, track);
}

void pose_bone(DocumentState& s, int bone, const Eigen::Vector3d& xzx) {
  s.skeleton[bone].xzx = clamped(s.skeleton[bone], xzx);
  if (track_of(s, bone)) s.posed[bone] = 1;
}

void check_time(const DocumentState& s, double t, const std::string& command) {
  if (!std::isfinite(t) || t < 0 || t > s.clip().length)
    reject(command, "time " + std::to_string(t) + " s lies outside the clip [0, " + std::to_string(s.clip().length) + "]");
}

void check_key(const DocumentState& s, const KeyRef& key, const std::string& command) {
  const Track* track = find_track(s, key.bone);
  const bool found = track && std::any_of(track->keys.begin(), track->keys.end(),
                                          [&](const Keyframe& k) { return k.first == key.time; });
  if (!found)
    reject(command, "bone " + std::to_string(key.bone) + " has no key at " + std::to_string(key.time) + " s");
}

void clamp_bone_and_keys(DocumentState& s, int bone) {
  Bone& b = s.skeleton[bone];
  b.xzx = clamped(b, b.xzx);
  if (Track* track = track_of(s, bone))
    for (Keyframe& key : track->keys) key.second = clamped(b, key.second);
}

void remove_empty_tracks(DocumentState& s) {
  std::vector<Track>& tracks = s.clip().tracks;
  for (const Track& track : tracks)
    if (track.keys.empty()) s.posed[track.bone] = 0;
  const auto empty = [](const Track& t) { return t.keys.empty(); };
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(), empty), tracks.end());
  std::vector<Track>& offsets = s.clip().translation_tracks;
  offsets.erase(std::remove_if(offsets.begin(), offsets.end(), empty), offsets.end());
}

void check_target(const DocumentState& s, int index, const std::string& command) {
  if (index < 0 || index >= static_cast<int>(s.targets.size()))
    reject(command, "IK target " + std::to_string(index) + " does not exist");
}

void check_clip(const DocumentState& s, int clip, const std::string& command) {
  if (clip < 0 || clip >= static_cast<int>(s.clips.size()))
    reject(command, "clip " + std::to_string(clip) + " does not exist (the document has " +
                        std::to_string(s.clips.size()) + ")");
}

void check_new_name(const DocumentState& s, const std::string& name, const std::string& command) {
  if (name.empty()) reject(command, "a clip needs a name");
  for (const DocumentClip& clip : s.clips)
    if (clip.name == name) reject(command, "a clip named \"" + name + "\" exists already");
}

// Another clip drives the bones: the user's overrides were made on the old one.
void switch_to(DocumentState& s, int clip) {
  s.current = clip;
  std::fill(s.posed.begin(), s.posed.end(), 0);
  for (std::vector<char>& set : s.morph_posed) std::fill(set.begin(), set.end(), 0);
}

}  // namespace

Command set_angles(int bone, const Eigen::Vector3d& xzx) {
  return set_bones_angles({bone}, {xzx}, "Set angles of bone " + std::to_string(bone),
                          "angles:" + std::to_string(bone));
}

Command set_bones_angles(const std::vector<int>& bones, const std::vector<Eigen::Vector3d>& xzx,
                         const std::string& label, const std::string& merge_key) {
  return {label, merge_key, [bones, xzx, label](DocumentState& s) {
            if (bones.size() != xzx.size()) reject(label, "one angle triple per bone is needed");
            for (std::size_t i = 0; i < bones.size(); ++i) {
              check_bone(s, bones[i], label);
              check_finite(xzx[i], label, "angles");
            }
            for (std::size_t i = 0; i < bones.size(); ++i) pose_bone(s, bones[i], xzx[i]);
          }};
}

Command reset_bone(int bone) {
  const std::string label = "Reset bone " + std::to_string(bone);
  return {label, "", [bone, label](DocumentState& s) {
            check_bone(s, bone, label);
            pose_bone(s, bone, Eigen::Vector3d::Zero());
          }};
}

Command reset_pose() {
  return {"Reset pose", "", [](DocumentState& s) {
            for (std::size_t i = 0; i < s.skeleton.size(); ++i) pose_bone(s, static_cast<int>(i), Eigen::Vector3d::Zero());
          }};
}

Command revert_to_keys() {
  return {"Revert pose to keys", "", [](DocumentState& s) {
            std::fill(s.posed.begin(), s.posed.end(), 0);
            for (std::vector<char>& set : s.morph_posed) std::fill(set.begin(), set.end(), 0);
          }};
}

Command set_limits(int bone, const Eigen::Vector3d& xzx_min, const Eigen::Vector3d& xzx_max) {
  const std::string label = "Set limits of bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (xzx_min.hasNaN() || xzx_max.hasNaN()) reject(label, "limits must be numbers");
            for (int a = 0; a < 3; ++a)
              if (xzx_min[a] > xzx_max[a])
                reject(label, "angle " + std::to_string(a + 1) + ": minimum " + std::to_string(xzx_min[a]) +
                                  " exceeds maximum " + std::to_string(xzx_max[a]));
            s.skeleton[bone].xzx_min = xzx_min;
            s.skeleton[bone].xzx_max = xzx_max;
            clamp_bone_and_keys(s, bone);
          }};
}

Command lock_angle(int bone, int axis, double value) {
  const std::string label = "Lock angle of bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (axis < 0 || axis > 2) reject(label, "axis must be 0, 1 or 2");
            if (!std::isfinite(value)) reject(label, "the locked value must be finite");
            s.skeleton[bone].xzx_min[axis] = s.skeleton[bone].xzx_max[axis] = value;
            clamp_bone_and_keys(s, bone);
          }};
}

Command free_angle(int bone, int axis) {
  const std::string label = "Free angle of bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            if (axis < 0 || axis > 2) reject(label, "axis must be 0, 1 or 2");
            s.skeleton[bone].xzx_min[axis] = -std::numeric_limits<double>::infinity();
            s.skeleton[bone].xzx_max[axis] = std::numeric_limits<double>::infinity();
          }};
}

Command add_ik_target(int bone, const Eigen::Vector3d& position) {
  const std::string label = "Add IK target on bone " + std::to_string(bone);
  return {label, "", [=](DocumentState& s) {
            check_bone(s, bone, label);
            check_finite(position, label, "the target position");
            for (const IkTarget& t : s.targets)
              if (t.bone == bone) reject(label, "bone " + std::to_string(bone) + " already has a target");
            s.targets.push_back({bone, position, false});
          }};
}

Command remove_ik_target(int index) {
  const std::string label = "Remove IK target " + std::to_string(index);
  return {label, "", [=](DocumentState& s) {
            check_target(s, index, label);
            s.targets.erase(s.targets.begin() + index);
          }};
}

Command move_ik_target(int index, const Eigen::Vector3d& position) {
  const std::string label = "Move IK target " + std::to_string(index);
  return {label, "target:" + std::to_string(index), [=](DocumentState& s) {
            check_target(s, index, label);
            check_finite(position, label, "the target position");
            s.targets[index].position = position;
          }};
}

Command set_target_pinned(int index, bool pinned) {
  const std::string label = std::string(pinned ? "Pin" : "Unpin") + " IK target " + std::to_string(index);
  return {label, "", [=](DocumentState& s) {
            check_target(s, index, label);
            s.targets[index].pinned = pinned;
          }};
}

Command set_target_goals(int index, const IkTarget& goals, const std::string& label, const std::string& merge_key) {
  return {label, merge_key, [=](DocumentState& s) {
            check_target(s, index, label);
            if (!goals.orientation.allFinite() || std::abs(goals.orientation.norm() - 1.0) > 1e-4)
              reject(label, "the orientation must be a unit quaternion");
            check_finite(goals.pole, label, "the pole");
            int depth = 0;
            for (int b = s.targets[index].bone; b >= 0; b = s.skeleton[b].parent) ++depth;
            if (goals.chain < 0 || goals.chain > depth)
              reject(label, "the chain length must be 0 (every ancestor) to " + std::to_string(depth));
            if (!std::isfinite(goals.position_weight) || !std::isfinite(goals.rotation_weight) ||
                goals.position_weight < 0 || goals.rotation_weight < 0)
              reject(label, "weights must be finite and not negative");
            IkTarget& t = s.targets[index];
            t.oriented = goals.oriented;
            t.orientation = goals.orientation.normalized();
            t.has_pole = goals.has_pole;
            t.pole = goals.pole;
            t.chain = goals.chain;
            t.position_weight = goals.position_weight;
            t.rotation_weight = goals.rotation_weight;
          }};
}

Command insert_keys(const std::vector<int>& bones, const std::vector<Eigen::Vector3d>& xzx, double time,
                    const std::string& label) {
  return {label, "", [=](DocumentState& s) {
            if (bones.size() != xzx.size()) reject(label, "one angle triple per bone is needed");
            check_time(s, time, label);
            for (std::size_t i = 0; i < bones.size(); ++i) {
              check_bone(s, bones[i], label);
              check_finite(xzx[i], label, "key angles");
            }
            for (std::size_t i = 0; i < bones.size(); ++i) {
              const int bone = bones[i];
              const Eigen::Vector3d value = clamped(s.skeleton[bone], xzx[i]);
              Track& track = track_for(s, bone);
              auto at = std::lower_bound(track.keys.begin(), track.keys.end(), time,
                                         [](const Keyframe& k, double t) { return k.first < t; });
              if (at != track.keys.end() && at->first == time)
                at->second = value;
              else
                track.keys.insert(at, {time, value});
              s.skeleton[bone].xzx = value;
              s.posed[bone] = 0;
            }
          }};
}

Command delete_keys(const std::vector<KeyRef>& keys) {
  const std::string label = "Delete " + std::to_string(keys.size()) + " keys";
  return {label, "", [=](DocumentState& s) {
            for (const KeyRef& key : keys) check_key(s, key, label);
            for (const KeyRef& key : keys) {
              Track& track = *track_of(s, key.bone);
              auto at = std::find_if(track.keys.begin(), track.keys.end(),
                                     [&](const Keyframe& k) { return k.first == key.time; });
              if (at == track.keys.end()) continue;  // listed twice
              // A bone whose last key goes keeps the pose that key gave it.
              if (track.keys.size() == 1) s.skeleton[key.bone].xzx = at->second;
              track.keys.erase(at);
              for (Track& offsets : s.clip().translation_tracks)
                if (offsets.bone == key.bone)
                  offsets.keys.erase(std::remove_if(offsets.keys.begin(), offsets.keys.end(),
                                                    [&](const Keyframe& k) { return k.first == key.time; }),
                                     offsets.keys.end());
            }
            remove_empty_tracks(s);
          }};
}

Command move_keys(const std::vector<KeyRef>& keys, double dt) {
  const std::string label = "Move " + std::to_string(keys.size()) + " keys";
  return {label, "move-keys", [=](DocumentState& s) {
            if (!std::isfinite(dt)) reject(label, "the time shift must be finite");
            for (const KeyRef& key : keys) {
              check_key(s, key, label);
              check_time(s, key.time + dt, label);
            }
            const auto shift = [&](std::vector<Track> tracks) {
              for (Track& track : tracks) {
                std::vector<Keyframe> kept, shifted;
                for (const Keyframe& k : track.keys) {
                  const bool selected = std::any_of(keys.begin(), keys.end(), [&](const KeyRef& r) {
                    return r.bone == track.bone && r.time == k.first;
                  });
                  (selected ? shifted : kept).push_back({selected ? k.first + dt : k.first, k.second});
                }
                kept.insert(kept.end(), shifted.begin(), shifted.end());
                std::sort(kept.begin(), kept.end(),
                          [](const Keyframe& a, const Keyframe& b) { return a.first < b.first; });
                for (std::size_t k = 1; k < kept.size(); ++k)
                  if (kept[k].first == kept[k - 1].first)
                    reject(label, "bone " + std::to_string(track.bone) + " would have two keys at " +
                                      std::to_string(kept[k].first) + " s");
                track.keys = std::move(kept);
              }
              return tracks;
            };
            std::vector<Track> moved = shift(s.clip().tracks);
            std::vector<Track> moved_offsets = shift(s.clip().translation_tracks);
            s.clip().tracks = std::move(moved);
            s.clip().translation_tracks = std::move(moved_offsets);
          }};
}

Command set_interpolation(int bone, Interpolation interpolation) {
  const std::string label = std::string("Set interpolation of bone ") + std::to_string(bone) + " to " +
                            interpolation_name(interpolation);
  return {label, "", [=](DocumentState& s) {
            Track* track = track_of(s, bone);
            if (!track) reject(label, "bone " + std::to_string(bone) + " has no keys");
            track->interpolation = interpolation;
          }};
}

Command set_key_values(const std::vector<KeyValue>& values, const std::string& label, const std::string& merge_key) {
  return {label, merge_key, [=](DocumentState& s) {
            for (const KeyValue& v : values) {
              check_key(s, v.point.key, label);
              if (v.point.channel < 0 || v.point.channel > 2) reject(label, "the angle must be 0, 1 or 2");
              if (!std::isfinite(v.value)) reject(label, "key values must be finite numbers");
            }
            for (const KeyValue& v : values) {
              const Bone& bone = s.skeleton[v.point.key.bone];
              const int c = v.point.channel;
              for (Keyframe& k : track_of(s, v.point.key.bone)->keys)
                if (k.first == v.point.key.time) k.second[c] = std::clamp(v.value, bone.xzx_min[c], bone.xzx_max[c]);
            }
          }};
}

Command set_clip_length(double seconds) {
  const std::string label = "Set clip length";
  return {label, "", [=](DocumentState& s) {
            if (!std::isfinite(seconds) || seconds <= 0) reject(label, "the clip length must be a positive number of seconds");
            for (const Track& track : s.clip().tracks)
              if (!track.keys.empty() && track.keys.back().first > seconds)
                reject(label, "bone " + std::to_string(track.bone) + " has a key at " +
                                  std::to_string(track.keys.back().first) + " s, after the new end");
            if (s.clip().preview.on && s.clip().preview.end > seconds)
              reject(label, "the preview range ends at " + std::to_string(s.clip().preview.end) +
                                " s, after the new end");
            for (const Marker& m : s.clip().markers)
              if (m.time > seconds)
                reject(label, "marker \"" + m.name + "\" lies at " + std::to_string(m.time) + " s, after the new end");
            for (const Track& track : s.clip().translation_tracks)
              if (track.keys.back().first > seconds)
                reject(label, "bone " + std::to_string(track.bone) + " has an offset key at " +
                                  std::to_string(track.keys.back().first) + " s, after the new end");
            for (const MorphTrack& track : s.clip().morph_tracks)
              if (track.keys.back().first > seconds)
                reject(label, "morph " + std::to_string(track.set) + ":" + std::to_string(track.target) +
                                  " has a key at " + std::to_string(track.keys.back().first) + " s, after the new end");
            s.clip().length = seconds;
          }};
}

Command replace_tracks(const std::vector<Track>& tracks, const std::string& label) {
  return {label, "", [=](DocumentState& s) {
            const double length = s.clip().length;
            for (const Track& track : tracks) {
              check_bone(s, track.bone, label);
              for (std::size_t k = 0; k < track.keys.size(); ++k) {
                const double t = track.keys[k].first;
                if (!std::isfinite(t) || t < 0 || t > length) reject(label, "a key lies outside the clip");
                check_finite(track.keys[k].second, label, "key angles");
                if (k && track.keys[k].first <= track.keys[k - 1].first) reject(label, "keys must be sorted by time");
              }
            }
            std::vector<Track>& mine = s.clip().tracks;
            mine = tracks;
            std::sort(mine.begin(), mine.end(), [](const Track& a, const Track& b) { return a.bone < b.bone; });
            for (std::size_t i = 1; i < mine.size(); ++i)
              if (mine[i].bone == mine[i - 1].bone) reject(label, "two tracks for one bone");
            remove_empty_tracks(s);
            for (Track& track : mine)
              for (Keyframe& key : track.keys) key.second = clamped(s.skeleton[track.bone], key.second);
            std::fill(s.posed.begin(), s.posed.end(), 0);
          }};
}

std::string unused_clip_name(const DocumentState& state, const std::string& wanted) {
  const auto taken = [&](const std::string& name) {
    return std::any_of(state.clips.begin(), state.clips.end(), [&](const DocumentClip& c) { return c.name == name; });
  };
  const std::string base = wanted.empty() ? "clip" : wanted;
  std::string name = base;
  for (int k = 2; taken(name); ++k) name = base + " " + std::to_string(k);
  return name;
}

Command add_clip(const std::string& name, double length) {
  const std::string label = "Add clip \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_new_name(s, name, label);
            if (!std::isfinite(length) || length <= 0) reject(label, "the clip length must be a positive number of seconds");
            s.clips.push_back({name, length, {}, -1, {}, {}});
            switch_to(s, static_cast<int>(s.clips.size()) - 1);
          }};
}

Command add_keyed_clip(const DocumentClip& clip) {
  const std::string label = "Add clip \"" + clip.name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_new_name(s, clip.name, label);
            if (!std::isfinite(clip.length) || clip.length <= 0)
              reject(label, "the clip length must be a positive number of seconds");
            if (clip.source != -1) reject(label, "a keyed clip has no source clip");
            for (const std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks}) {
              for (std::size_t i = 0; i < tracks->size(); ++i) {
                const Track& track = (*tracks)[i];
                check_bone(s, track.bone, label);
                if (i && track.bone <= (*tracks)[i - 1].bone) reject(label, "tracks must be sorted by bone, one per bone");
                if (track.keys.empty()) reject(label, "a track needs at least one key");
                for (std::size_t k = 0; k < track.keys.size(); ++k) {
                  const double t = track.keys[k].first;
                  if (!std::isfinite(t) || t < 0 || t > clip.length) reject(label, "a key lies outside the clip");
                  if (k && t <= track.keys[k - 1].first) reject(label, "keys must be sorted by time");
                  check_finite(track.keys[k].second, label, "key values");
                }
              }
            }
            if (!clip.morph_tracks.empty() || clip.preview.on || !clip.markers.empty())
              reject(label, "a keyed clip brings no morph keys, preview range or markers");
            s.clips.push_back(clip);
            switch_to(s, static_cast<int>(s.clips.size()) - 1);
          }};
}

Command rename_clip(int clip, const std::string& name) {
  const std::string label = "Rename clip " + std::to_string(clip) + " to \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_clip(s, clip, label);
            if (s.clips[clip].name == name) return;
            check_new_name(s, name, label);
            s.clips[clip].name = name;
          }};
}

Command duplicate_clip(int clip, const std::string& name) {
  const std::string label = "Duplicate clip " + std::to_string(clip) + " as \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_clip(s, clip, label);
            check_new_name(s, name, label);
            DocumentClip copy = s.clips[clip];
            copy.name = name;
            s.clips.insert(s.clips.begin() + clip + 1, std::move(copy));
            switch_to(s, clip + 1);
          }};
}

Command delete_clip(int clip) {
  const std::string label = "Delete clip " + std::to_string(clip);
  return {label, "", [=](DocumentState& s) {
            check_clip(s, clip, label);
            if (s.clips.size() == 1) reject(label, "a document keeps at least one clip");
            s.clips.erase(s.clips.begin() + clip);
            switch_to(s, std::min(clip, static_cast<int>(s.clips.size()) - 1));
          }};
}

Command choose_clip(int clip) {
  const std::string label = "Edit clip " + std::to_string(clip);
  return {label, "", [=](DocumentState& s) {
            check_clip(s, clip, label);
            switch_to(s, clip);
          }};
}

namespace {

void check_marker(const DocumentState& s, int marker, const std::string& command) {
  if (marker < 0 || marker >= static_cast<int>(s.clip().markers.size()))
    reject(command, "marker " + std::to_string(marker) + " does not exist (the clip has " +
                        std::to_string(s.clip().markers.size()) + ")");
}

void check_new_marker_name(const DocumentState& s, const std::string& name, const std::string& command) {
  if (name.empty()) reject(command, "a marker needs a name");
  for (const Marker& m : s.clip().markers)
    if (m.name == name) reject(command, "a marker named \"" + name + "\" exists already");
}

}  // namespace

Command set_preview_range(double start, double end, const std::string& merge_key) {
  const std::string label = "Set preview range";
  return {label, merge_key, [=](DocumentState& s) {
            check_time(s, start, label);
            check_time(s, end, label);
            if (start >= end) reject(label, "the range must start before it ends");
            s.clip().preview = {true, start, end};
          }};
}

Command clear_preview_range() {
  return {"Clear preview range", "", [](DocumentState& s) { s.clip().preview = {}; }};
}

Command add_marker(const std::string& name, double time) {
  const std::string label = "Add marker \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_new_marker_name(s, name, label);
            check_time(s, time, label);
            s.clip().markers.push_back({name, time});
          }};
}

Command rename_marker(int marker, const std::string& name) {
  const std::string label = "Rename marker " + std::to_string(marker) + " to \"" + name + "\"";
  return {label, "", [=](DocumentState& s) {
            check_marker(s, marker, label);
            if (s.clip().markers[marker].name == name) return;
            check_new_marker_name(s, name, label);
            s.clip().markers[marker].name = name;
          }};
}

Command move_marker(int marker, double time, const std::string& merge_key) {
  const std::string label = "Move marker " + std::to_string(marker);
  return {label, merge_key, [=](DocumentState& s) {
            check_marker(s, marker, label);
            check_time(s, time, label);
            s.clip().markers[marker].time = time;
          }};
}

Command delete_marker(int marker) {
  const std::string label = "Delete marker " + std::to_string(marker);
  return {label, "", [=](DocumentState& s) {
            check_marker(s, marker, label);
            s.clip().markers.erase(s.clip().markers.begin() + marker);
          }};
}

Command autokeyed(const Command& pose_edit, const std::vector<int>& bones, double time) {
  const std::string label = pose_edit.label + " (autokey)";
  return {label, pose_edit.merge_key, [=](DocumentState& s) {
            pose_edit.apply(s);
            std::vector<Eigen::Vector3d> angles;
            for (int b : bones) {
              check_bone(s, b, label);
              angles.push_back(s.skeleton[b].xzx);
            }
            insert_keys(bones, angles, time, label).apply(s);
          }};
}

Command combine(const std::string& label, const std::string& merge_key, const std::vector<Command>& commands) {
  return {label, merge_key, [commands](DocumentState& s) {
            for (const Command& command : commands) command.apply(s);
          }};
}

}  // namespace kinema

#include "editor/session/session.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <set>

#include "kinema/document/bake_clip.h"
#include "editor/viewport/camera.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/document/onion_skins.h"
#include "kinema/offline/export_gltf.h"
#include "editor/viewport/picking.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/ik_job.h"

namespace kinema::editor {

Session::Session(Document document) : doc(std::move(document)) { evaluate(); }

bool Session::execute(const Command& command) {
  try {
    history.execute(doc.state, command);
    // The shown pose follows at once, so that what comes next in this frame
    // (a key, a script line, a panel) sees the edit.
    animate(0);
    forward();
    return true;
  } catch (const Error& e) {
    report(e.what());
    history.end_gesture();
    return false;
  }
}

namespace {

// Drops selections that no longer exist after an undo, redo or open.
void sanitise_selection(Document& doc) {
  if (doc.selected_bone >= static_cast<int>(doc.state.skeleton.size())) doc.selected_bone = -1;
  auto gone = [&](const KeyRef& key) {
    const Track* track = find_track(doc.state, key.bone);
    return !track || std::none_of(track->keys.begin(), track->keys.end(),
                                  [&](const Keyframe& k) { return k.first == key.time; });
  };
  doc.selected_keys.erase(std::remove_if(doc.selected_keys.begin(), doc.selected_keys.end(), gone),
                          doc.selected_keys.end());
}

}  // namespace

void Session::undo() {
  end_drag();
  if (!history.undo(doc.state)) report("Nothing to undo.");
  sanitise_selection(doc);
  scrub(doc.time);
  animate(0);
  forward();
}

void Session::redo() {
  end_drag();
  if (!history.redo(doc.state)) report("Nothing to redo.");
  sanitise_selection(doc);
  scrub(doc.time);
  animate(0);
  forward();
}

void Session::animate(double dt) {
  if (doc.playing && dt > 0) {
    bool still_playing = true;
    doc.time = advance_playhead(doc, dt, still_playing);
    doc.playing = still_playing;
  }
  animate_skeleton(doc, shown);
  if (editing_skeleton)  // the rest pose: what skeleton edits move
    for (Bone& bone : shown) {
      bone.xzx.setZero();
      bone.motion.setIdentity();
    }
}

void Session::solve_ik() {
  if (dragged_target < 0 || dragged_target >= static_cast<int>(doc.state.targets.size())) return;
  // The dragged target as the gesture has it, and every pinned one.
  std::vector<IkTarget> targets;
  for (std::size_t i = 0; i < doc.state.targets.size(); ++i)
    if (static_cast<int>(i) == dragged_target)
      targets.push_back(drag_goal);
    else if (doc.state.targets[i].pinned)
      targets.push_back(doc.state.targets[i]);
  const Eigen::Index k = static_cast<Eigen::Index>(targets.size());
  IkJob job;
  job.skeleton = &shown;
  job.effectors.resize(k);
  job.targets.resize(3 * k);
  // Goals beyond positions only when some target has them: plain targets
  // give the plain job, exactly as before they existed.
  bool weighted = false, chained = false;
  for (const IkTarget& t : targets) {
    weighted |= t.position_weight != 1.0 || (t.oriented && t.rotation_weight != 1.0);
    chained |= t.chain != 0;
  }
  if (weighted) job.weights.resize(2 * k);
  if (chained) job.chain_lengths.resize(k);
  for (Eigen::Index e = 0; e < k; ++e) {
    const IkTarget& t = targets[e];
    job.effectors(e) = t.bone;
    job.targets.segment<3>(3 * e) = t.position;
    if (t.oriented) {
      job.oriented.conservativeResize(job.oriented.size() + 1);
      job.oriented(job.oriented.size() - 1) = static_cast<int>(e);
      job.orientations.conservativeResize(job.orientations.size() + 4);
      job.orientations.tail<4>() = t.orientation;
    }
    if (t.has_pole) {
      job.poled.conservativeResize(job.poled.size() + 1);
      job.poled(job.poled.size() - 1) = static_cast<int>(e);
      job.poles.conservativeResize(job.poles.size() + 3);
      job.poles.tail<3>() = t.pole;
    }
    if (weighted) job.weights.segment<2>(2 * e) = Eigen::Vector2d(t.position_weight, t.rotation_weight);
    if (chained) job.chain_lengths(e) = t.chain;
  }
  job.solver = doc.ik_solver;
  job.max_iterations = doc.ik_iterations;
  const std::string merge = "drag:" + std::to_string(dragged_target);
  std::vector<Command> steps = {move_ik_target(dragged_target, drag_goal.position),
                                set_target_goals(dragged_target, drag_goal, "IK target goals")};
  try {
    job.Run();
    ik_objective = job.objective;
    ik_iterations = job.iterations;
    ik_converged = job.converged;
    std::vector<int> bones;
    std::vector<Eigen::Vector3d> angles;
    for (std::size_t b = 0; b < shown.size(); ++b) {
      const Eigen::Vector3d a = job.angles.segment<3>(3 * static_cast<int>(b));
      if (a != shown[b].xzx || drag_moved_bones.count(static_cast<int>(b))) {
        drag_moved_bones.insert(static_cast<int>(b));
        bones.push_back(static_cast<int>(b));
        angles.push_back(a);
      }
    }
    if (!bones.empty()) steps.push_back(set_bones_angles(bones, angles, "IK pose"));
  } catch (const Error& e) {
    report(e.what());
    end_drag();
    return;
  }
  const std::vector<int> posed(drag_moved_bones.begin(), drag_moved_bones.end());
  edit_pose(combine("Drag IK target " + std::to_string(dragged_target), merge, steps), posed);
}

void Session::forward() {
  try {
    forward_kinematics(shown, T);
    motion_paths.update(doc, motion_path_bones(doc));
    ghosts.clear();
    if (doc.display.onion.on) onion_ghosts(doc, kFrameRate, ghosts);
  } catch (const Error& e) {
    report(e.what());
  }
}

Eigen::Vector3d Session::tip(int bone) const {
  Eigen::Vector3d a, b;
  bone_segment(shown[bone], T[bone], a, b);
  return b;
}

Eigen::Vector3d Session::tail(int bone) const {
  Eigen::Vector3d a, b;
  bone_segment(shown[bone], T[bone], a, b);
  return a;
}

void Session::scrub(double t) {
  if (!std::isfinite(t)) return;
  doc.time = std::clamp(t, 0.0, timeline_length(doc));
}

void Session::toggle_play() {
  double start = 0, end = 0;
  playback_range(doc, start, end);
  // Play starts inside the range: from its start when the playhead is outside it or stopped at its end.
  if (!doc.playing && (doc.time < start || doc.time > end || (!doc.loop && doc.time >= end))) doc.time = start;
  doc.playing = !doc.playing;
}

void Session::jump_to_start() {
  double start = 0, end = 0;
  playback_range(doc, start, end);
  scrub(start);
}

void Session::jump_to_end() {
  double start = 0, end = 0;
  playback_range(doc, start, end);
  scrub(end);
}

bool Session::jump_to_key(int direction) {
  const Track* selected = doc.selected_bone >= 0 ? find_track(doc.state, doc.selected_bone) : nullptr;
  std::vector<const Track*> tracks;
  if (selected)
    tracks.push_back(selected);
  else
    for (const Track& track : doc.state.clip().tracks) tracks.push_back(&track);
  // Keys closer than a thousandth of a frame count as the playhead's own.
  const double tolerance = 1e-3 / kFrameRate;
  bool found = false;
  double best = 0;
  for (const Track* track : tracks)
    for (const Keyframe& key : track->keys) {
      const double t = key.first;
      const bool ahead = direction > 0 ? t > doc.time + tolerance : t < doc.time - tolerance;
      if (ahead && (!found || (direction > 0 ? t < best : t > best))) {
        best = t;
        found = true;
      }
    }
  if (!found) return false;
  doc.playing = false;
  scrub(best);
  return true;
}

void Session::step_frames(int frames) {
  doc.playing = false;
  const double frame = std::round(doc.time * kFrameRate) + frames;
  scrub(frame / kFrameRate);
}

void Session::key_bones(const std::vector<int>& bones) {
  if (bones.empty()) return;
  std::vector<Eigen::Vector3d> angles;
  for (int b : bones) angles.push_back(shown.at(b).xzx);
  if (execute(insert_keys(bones, angles, doc.time,
                          bones.size() == 1 ? "Key bone " + std::to_string(bones[0]) : "Key " + std::to_string(bones.size()) + " bones"))) {
    doc.selected_keys.clear();
    for (int b : bones) doc.selected_keys.push_back({b, doc.time});
  }
}

void Session::key_selected() {
  if (doc.selected_bone >= 0)
    key_bones({doc.selected_bone});
  else
    key_all();
}

void Session::key_all() { key_bones(every_bone()); }

std::vector<int> Session::every_bone() const {
  std::vector<int> bones(doc.state.skeleton.size());
  for (std::size_t i = 0; i < bones.size(); ++i) bones[i] = static_cast<int>(i);
  return bones;
}

void Session::delete_selected_keys() {
  if (doc.selected_keys.empty()) return;
  if (execute(delete_keys(doc.selected_keys))) doc.selected_keys.clear();
}

void Session::select_key(const KeyRef& key, bool add) {
  auto at = std::find(doc.selected_keys.begin(), doc.selected_keys.end(), key);
  if (!add) {
    doc.selected_keys = {key};
    return;
  }
  if (at == doc.selected_keys.end())
    doc.selected_keys.push_back(key);
  else
    doc.selected_keys.erase(at);
}

void Session::copy_pose() {
  clipboard_bones.clear();
  clipboard_angles.clear();
  std::set<int> bones;
  for (const KeyRef& k : doc.selected_keys) bones.insert(k.bone);
  if (bones.empty() && doc.selected_bone >= 0) bones.insert(doc.selected_bone);
  if (bones.empty())
    for (std::size_t i = 0; i < shown.size(); ++i) bones.insert(static_cast<int>(i));
  for (int b : bones) {
    clipboard_bones.push_back(b);
    clipboard_angles.push_back(shown[b].xzx);
  }
}

void Session::paste_pose() {
  if (clipboard_bones.empty()) {
    report("Nothing copied yet: Ctrl+C copies the pose of the selection.");
    return;
  }
  edit_pose(set_bones_angles(clipboard_bones, clipboard_angles, "Paste pose"), clipboard_bones);
}

bool Session::edit_pose(const Command& edit, const std::vector<int>& bones) {
  return execute(doc.autokey && !bones.empty() ? autokeyed(edit, bones, doc.time) : edit);
}

bool Session::set_morph(int set, int target, double weight) {
  const Command edit = set_morph_weight(set, target, weight);
  return execute(doc.autokey ? autokeyed_morph(edit, set, target, doc.time) : edit);
}

void Session::key_morph(int set, int target) {
  const MorphWeights shown_weights = shown_morph_weights(doc);
  if (set < 0 || set >= static_cast<int>(shown_weights.size()) || target < 0 ||
      target >= static_cast<int>(shown_weights[set].size())) {
    report("No morph target " + std::to_string(set) + ":" + std::to_string(target) + " to key.");
    return;
  }
  execute(insert_morph_key(set, target, shown_weights[set][target], doc.time,
                           "Key morph " + doc.rig->morphs[set].name + ":" + doc.rig->morphs[set].targets[target].name));
}

bool Session::unkey_morph(int set, int target) {
  const MorphTrack* track = find_morph_track(doc.state, set, target);
  const bool keyed_here = track && std::any_of(track->keys.begin(), track->keys.end(),
                                               [&](const WeightKey& k) { return k.first == doc.time; });
  if (!keyed_here) {
    report("Morph " + std::to_string(set) + ":" + std::to_string(target) + " has no key at the playhead.");
    return false;
  }
  return execute(delete_morph_keys({{set, target, doc.time}}));
}

void Session::add_marker_at_playhead() {
  const std::string frame = "F_" + std::to_string(std::lround(doc.time * kFrameRate));
  std::string name = frame;
  for (int n = 2; marker_index(name) >= 0; ++n) name = frame + "." + std::to_string(n);
  execute(add_marker(name, doc.time));
}

int Session::marker_index(const std::string& name) const {
  const std::vector<Marker>& markers = doc.state.clip().markers;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return static_cast<int>(i);
  return -1;
}

void Session::add_target_at_tip(int bone) {
  if (bone < 0 || bone >= static_cast<int>(shown.size())) {
    report("Select a bone to put an IK target at its tip.");
    return;
  }
  execute(add_ik_target(bone, tip(bone)));
}

void Session::begin_drag(int target) {
  if (target < 0 || target >= static_cast<int>(doc.state.targets.size())) return;
  history.end_gesture();
  dragged_target = target;
  drag_goal = doc.state.targets[target];
  drag_moved_bones.clear();
}

void Session::drag_to(const Eigen::Vector3d& position) {
  if (dragged_target >= 0 && position.allFinite()) drag_goal.position = position;
}

void Session::drag_orientation_to(const Eigen::Vector4d& orientation) {
  if (dragged_target >= 0 && orientation.allFinite() && orientation.norm() > 0)
    drag_goal.orientation = orientation.normalized();
}

void Session::drag_pole_to(const Eigen::Vector3d& pole) {
  if (dragged_target >= 0 && pole.allFinite()) drag_goal.pole = pole;
}

void Session::end_drag() {
  dragged_target = -1;
  history.end_gesture();
}

void Session::orient_target(int target, bool on) {
  if (target < 0 || target >= static_cast<int>(doc.state.targets.size())) return;
  IkTarget goals = doc.state.targets[target];
  goals.oriented = on;
  if (on) goals.orientation = frame_orientation(goals.bone);
  execute(set_target_goals(target, goals, std::string(on ? "Orient" : "Unorient") + " IK target " + std::to_string(target)));
}

void Session::pole_target(int target, bool on) {
  if (target < 0 || target >= static_cast<int>(doc.state.targets.size())) return;
  IkTarget goals = doc.state.targets[target];
  goals.has_pole = on;
  if (on) {
    // Away from the root–tip line through the middle joint, one longest bone out.
    std::vector<int> chain;
    for (int b = goals.bone; b >= 0 && (goals.chain == 0 || static_cast<int>(chain.size()) < goals.chain);
         b = shown[b].parent)
      chain.push_back(b);
    if (chain.size() < 2) {
      report("A pole needs a chain of at least 2 bones (the target's chain length is " +
             std::to_string(chain.size()) + ").");
      return;
    }
    Eigen::Vector3d root, middle;
    chain_joints(goals, root, middle);
    const Eigen::Vector3d end = tip(goals.bone);
    const Eigen::Vector3d u = (end - root).normalized();
    Eigen::Vector3d out = (middle - root) - u * u.dot(middle - root);
    if (out.norm() < 1e-9) out = u.unitOrthogonal();
    double scale = 0;
    for (const Bone& b : shown) scale = std::max(scale, b.length);
    goals.pole = middle + out.normalized() * std::max(scale, 1e-6);
  }
  execute(set_target_goals(target, goals, std::string(on ? "Add pole to" : "Remove pole from") + " IK target " +
                                              std::to_string(target)));
}

void Session::chain_joints(const IkTarget& target, Eigen::Vector3d& root, Eigen::Vector3d& middle) const {
  std::vector<int> chain;  // bottom-up, as IkJob counts it
  for (int b = target.bone; b >= 0 && (target.chain == 0 || static_cast<int>(chain.size()) < target.chain);
       b = shown[b].parent)
    chain.push_back(b);
  const int n = static_cast<int>(chain.size());
  root = tail(chain.back());
  middle = tail(chain[n - 1 - n / 2]);
}

Eigen::Vector4d Session::frame_orientation(int bone) const {
  const Eigen::Quaterniond q((T[bone] * shown[bone].rest_T).linear());
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

std::vector<int> Session::ik_chain_bones() const {
  std::set<int> bones;
  for (const IkTarget& t : doc.state.targets)
    for (int b = t.bone; b >= 0 && b < static_cast<int>(doc.state.skeleton.size()) && !bones.count(b);
         b = doc.state.skeleton[b].parent)
      bones.insert(b);
  return {bones.begin(), bones.end()};
}

void Session::key_ik_pose() {
  const std::vector<int> bones = ik_chain_bones();
  if (bones.empty()) {
    report("No IK targets: add one at a bone's tip first.");
    return;
  }
  key_bones(bones);
}

void Session::frame_selected() {
  if (doc.selected_bone < 0 || doc.selected_bone >= static_cast<int>(shown.size())) {
    frame_all();
    return;
  }
  const Eigen::Vector3d a = tail(doc.selected_bone), b = tip(doc.selected_bone);
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.25 * std::max((b - a).norm(), 1e-6));
  frame_box(a.cwiseMin(b) - margin, a.cwiseMax(b) + margin, doc.camera);
}

void Session::frame_all() {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  if (doc.rig->V.rows() > 0) {
    lo = doc.rig->V.colwise().minCoeff().transpose();
    hi = doc.rig->V.colwise().maxCoeff().transpose();
  }
  for (std::size_t i = 0; i < shown.size(); ++i) {
    lo = lo.cwiseMin(tail(static_cast<int>(i))).cwiseMin(tip(static_cast<int>(i)));
    hi = hi.cwiseMax(tail(static_cast<int>(i))).cwiseMax(tip(static_cast<int>(i)));
  }
  if ((hi - lo).minCoeff() < -1e299) return;
  frame_box(lo, hi, doc.camera);
}

void Session::bake_current_clip() {
  const DocumentClip& clip = doc.state.clip();
  if (clip.source < 0) {
    report("Clip \"" + clip.name + "\" has no glTF motion to bake: its keys are editable already.");
    return;
  }
  const std::vector<Track> tracks = bake_clip(doc, doc.state.current);
  if (tracks.size() == clip.tracks.size()) {
    report("Clip \"" + clip.name + "\" is baked already: every bone its motion moves has keys.");
    return;
  }
  execute(replace_tracks(tracks, "Bake clip \"" + clip.name + "\""));
}

void Session::choose_clip(int clip) {
  if (clip == doc.state.current) return;
  if (execute(kinema::choose_clip(clip))) after_clip_change();
}

int Session::clip_index(const std::string& text) const {
  for (std::size_t k = 0; k < doc.state.clips.size(); ++k)
    if (doc.state.clips[k].name == text) return static_cast<int>(k);
  char* end = nullptr;
  const long k = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || k < 0 || k >= static_cast<long>(doc.state.clips.size())) return -1;
  return static_cast<int>(k);
}

void Session::after_clip_change() {
  doc.selected_keys.clear();
  scrub(doc.time);
}

bool Session::export_gltf(const std::string& path) {
  try {
    const Model model = document_model(doc);
    std::vector<int> clips(model.clips.size());
    for (std::size_t k = 0; k < clips.size(); ++k) clips[k] = static_cast<int>(k);
    const GltfExportJob job = kinema::export_gltf(model, clips, kExportRate, path, gltf_export_source(model, doc.rig->path));
    std::string left_out;
    for (const std::string& line : job.left_out) left_out += (left_out.empty() ? "" : "; ") + line;
    report("Exported " + path + " (" + std::to_string(clips.size()) + (clips.size() == 1 ? " clip)" : " clips)") +
           (left_out.empty() ? "" : ". Left out: " + left_out));
    return true;
  } catch (const Error& e) {
    report(e.what());
    return false;
  }
}

bool Session::save(const std::string& path) {
  try {
    save_document(doc, path);
    history.mark_saved();
    return true;
  } catch (const Error& e) {
    report(e.what());
    return false;
  }
}

bool Session::open(const std::string& path) {
  try {
    replace_document(open_document(path), true);
    return true;
  } catch (const Error& e) {
    report(e.what());
    return false;
  }
}

void Session::replace_document(Document document, bool saved) {
  end_drag();
  doc = std::move(document);
  retarget_source = {};  // its map was made for the old rig's bones
  dragged_handle = -1;
  pending_joint.reset();
  history.clear();
  if (!saved) history.mark_unsaved();
  evaluate();
}

}  // namespace kinema::editor

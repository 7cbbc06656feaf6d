#include "editor/script/script.h"

#include <algorithm>

#include "kinema/document/morph_names.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"

namespace kinema::editor {

void ScriptRunner::frame(Session& s, const ScriptHost& host) {
  if (drag_frames_left_ > 0) {
    --drag_frames_left_;
    const double f = 1.0 - static_cast<double>(drag_frames_left_) / drag_frames_total_;
    s.drag_to(drag_from_ + f * (drag_to_ - drag_from_));
    return;
  }
  if (scripted_drag_) {  // the frame after the last drag step
    s.end_drag();
    scripted_drag_ = false;
  }
  if (wait_ > 0) {
    --wait_;
    return;
  }
  while (next_ < steps_.size() && wait_ == 0 && drag_frames_left_ == 0) {
    if (steps_[next_].verb == "screenshot" && host.textures_pending && host.textures_pending()) return;
    const ScriptStep& step = steps_[next_++];
    try {
      run(step, s, host);
      if (step.verb != "drag-target") s.history.end_gesture();  // each line is its own undo step
    } catch (const Error& e) {
      s.report(e.what());
      next_ = steps_.size();
    }
  }
}

void ScriptRunner::run(const ScriptStep& st, Session& s, const ScriptHost& host) {
  const std::string& v = st.verb;
  auto num = [&](std::size_t i) { return script_number(st, i, file_); };
  auto idx = [&](std::size_t i) { return script_integer(st, i, file_); };
  auto vec = [&](std::size_t i) { return Eigen::Vector3d(num(i), num(i + 1), num(i + 2)); };
  if (v == "wait-frames") wait_ = std::max(0, idx(0));
  else if (v == "scrub") s.scrub(num(0));
  else if (v == "step") s.step_frames(idx(0));
  else if (v == "play") s.doc.playing = true;
  else if (v == "pause") s.doc.playing = false;
  else if (v == "jump-start") s.jump_to_start();
  else if (v == "jump-end") s.jump_to_end();
  else if (v == "select") s.doc.selected_bone = idx(0) < static_cast<int>(s.doc.state.skeleton.size()) ? idx(0) : -1;
  else if (v == "set-angles") s.edit_pose(set_angles(idx(0), vec(1)), {idx(0)});
  else if (v == "set-limits") s.execute(set_limits(idx(0), vec(1), vec(4)));
  else if (v == "lock") {
    const int b = idx(0), a = idx(1);
    if (b < 0 || b >= static_cast<int>(s.shown.size()) || a < 0 || a > 2)
      throw Error(file_, "line " + std::to_string(st.line), "no such bone or axis");
    s.execute(lock_angle(b, a, s.shown[b].xzx[a]));
  } else if (v == "free") s.execute(free_angle(idx(0), idx(1)));
  else if (v == "reset-bone") s.edit_pose(reset_bone(idx(0)), {idx(0)});
  else if (v == "reset-pose") s.edit_pose(reset_pose(), s.every_bone());
  else if (v == "key-selected") s.key_selected();
  else if (v == "key-all") s.key_all();
  else if (v == "key-ik") s.key_ik_pose();
  else if (v == "select-key") s.select_key({idx(0), num(1)}, st.args.size() == 3);
  else if (v == "clear-keys") s.doc.selected_keys.clear();
  else if (v == "delete-keys") s.delete_selected_keys();
  else if (v == "move-keys") {
    const double dt = num(0);
    if (s.execute(move_keys(s.doc.selected_keys, dt))) {
      s.history.end_gesture();
      for (KeyRef& k : s.doc.selected_keys) k.time += dt;
    }
  } else if (v == "interpolation") {
    Interpolation i;
    if (!parse_interpolation(st.args[1], i))
      throw Error(file_, "line " + std::to_string(st.line), "unknown interpolation \"" + st.args[1] + "\"");
    s.execute(set_interpolation(idx(0), i));
  } else if (v == "clip-length") s.execute(set_clip_length(num(0)));
  else if (v == "copy-pose") s.copy_pose();
  else if (v == "paste-pose") s.paste_pose();
  else if (v == "add-target") s.add_target_at_tip(idx(0));
  else if (v == "remove-target") s.execute(remove_ik_target(idx(0)));
  else if (v == "pin-target") s.execute(set_target_pinned(idx(0), script_on_off(st, 1, file_)));
  else if (v == "orient-target") s.orient_target(idx(0), script_on_off(st, 1, file_));
  else if (v == "pole-target") s.pole_target(idx(0), script_on_off(st, 1, file_));
  else if (v == "chain-target" || v == "weight-target") {
    const int target = idx(0);
    if (target < 0 || target >= static_cast<int>(s.doc.state.targets.size()))
      throw Error(file_, "line " + std::to_string(st.line), "no IK target " + std::to_string(target));
    IkTarget goals = s.doc.state.targets[target];
    if (v == "chain-target") goals.chain = idx(1);
    else goals.position_weight = num(1), goals.rotation_weight = num(2);
    s.execute(set_target_goals(target, goals, (v == "chain-target" ? "Chain of IK target " : "Weights of IK target ") +
                                                  std::to_string(target)));
  }
  else if (v == "drag-target") {
    const int target = idx(0);
    if (target < 0 || target >= static_cast<int>(s.doc.state.targets.size()))
      throw Error(file_, "line " + std::to_string(st.line), "no IK target " + std::to_string(target));
    s.begin_drag(target);
    scripted_drag_ = true;
    drag_from_ = s.doc.state.targets[target].position;
    drag_to_ = vec(1);
    drag_frames_total_ = drag_frames_left_ = st.args.size() == 5 ? std::max(1, idx(4)) : 10;
  } else if (v == "solver") {
    s.doc.ik_solver = st.args[0];
    if (st.args.size() == 2) s.doc.ik_iterations = std::max(1, idx(1));
  } else if (v == "undo") s.undo();
  else if (v == "redo") s.redo();
  else if (v == "save") s.save(st.args[0]);
  else if (v == "open") s.open(st.args[0]);
  else if (v == "camera") {
    s.doc.camera.yaw = num(0);
    s.doc.camera.pitch = std::clamp(num(1), -89.0, 89.0);
    s.doc.camera.distance = std::max(1e-6, num(2));
  } else if (v == "frame-all") s.frame_all();
  else if (v == "frame-selected") s.frame_selected();
  else if (v == "display") {
    const bool on = script_on_off(st, 1, file_);
    Display& d = s.doc.display;
    const std::string& what = st.args[0];
    if (what == "mesh") d.mesh = on;
    else if (what == "wireframe") d.wireframe = on;
    else if (what == "bones") d.bones = on;
    else if (what == "weights") d.weight_colours = on;
    else if (what == "materials") d.materials = on;
    else if (what == "dqs") d.skinning = on ? SkinningMethod::Dqs : SkinningMethod::Lbs;
    else if (what == "paths") d.motion_paths = on;
    else if (what == "onion") d.onion.on = on;
    else throw Error(file_, "line " + std::to_string(st.line), "unknown display toggle \"" + what + "\"");
  } else if (v == "clip") {
    const int k = s.clip_index(st.args[0]);
    if (k < 0) throw Error(file_, "line " + std::to_string(st.line), "the document has no clip \"" + st.args[0] + "\"");
    s.choose_clip(k);
  } else if (v == "add-clip") {
    if (s.execute(add_clip(st.args[0], st.args.size() == 2 ? num(1) : s.doc.state.clip().length))) s.after_clip_change();
  } else if (v == "rename-clip") s.execute(rename_clip(idx(0), st.args[1]));
  else if (v == "duplicate-clip") {
    if (s.execute(duplicate_clip(idx(0), st.args[1]))) s.after_clip_change();
  } else if (v == "delete-clip") {
    if (s.execute(delete_clip(idx(0)))) s.after_clip_change();
  } else if (v == "bake") s.bake_current_clip();
  else if (v == "export") s.export_gltf(st.args[0]);
  else if (v == "screenshot") {
    if (host.screenshot) host.screenshot(st.args[0]);
  } else if (v == "playblast") {
    if (host.playblast) host.playblast(st.args[0]);
  } else if (v == "quit") {
    if (host.quit) host.quit();
  } else if (v == "next-key" || v == "prev-key") s.jump_to_key(v == "next-key" ? 1 : -1);
  else if (v == "preview-range") s.execute(set_preview_range(num(0), num(1)));
  else if (v == "clear-preview") s.execute(clear_preview_range());
  else if (v == "add-marker") {
    if (st.args.empty()) s.add_marker_at_playhead();
    else s.execute(add_marker(st.args[0], s.doc.time));
  } else if (v == "rename-marker" || v == "move-marker" || v == "delete-marker") {
    const int m = s.marker_index(st.args[0]);
    if (m < 0) throw Error(file_, "line " + std::to_string(st.line), "the clip has no marker \"" + st.args[0] + "\"");
    if (v == "rename-marker") s.execute(rename_marker(m, st.args[1]));
    else if (v == "move-marker") s.execute(move_marker(m, num(1)));
    else s.execute(delete_marker(m));
  } else if (v == "autokey") s.doc.autokey = script_on_off(st, 0, file_);
  else if (v == "edit-skeleton") {
    s.editing_skeleton = script_on_off(st, 0, file_);
    if (s.editing_skeleton) s.painting = false;
  } else if (v == "paint") {
    s.painting = script_on_off(st, 0, file_);
    if (s.painting) {
      s.doc.display.weight_colours = true;
      s.editing_skeleton = false;
    }
  } else if (v == "brush") {
    Session::Brush& brush = s.brush;
    const std::string& what = st.args[0];
    const std::string& arg = st.args[1];
    auto fail = [&](const std::string& problem) { throw Error(file_, "line " + std::to_string(st.line), problem); };
    if (what == "mode") {
      const char* names[] = {"add", "subtract", "set", "smooth"};
      const auto found = std::find(std::begin(names), std::end(names), arg);
      if (found == std::end(names)) fail("brush mode is add, subtract, set or smooth, not \"" + arg + "\"");
      brush.mode = static_cast<BrushMode>(found - std::begin(names));
    } else if (what == "falloff") {
      const char* names[] = {"smooth", "linear", "constant"};
      const auto found = std::find(std::begin(names), std::end(names), arg);
      if (found == std::end(names)) fail("brush falloff is smooth, linear or constant, not \"" + arg + "\"");
      brush.falloff = static_cast<BrushFalloff>(found - std::begin(names));
    } else if (what == "radius" || what == "strength" || what == "value") {
      const double x = script_number(st, 1, file_);
      if (what == "radius" && !(x > 0 && x <= 1)) fail("brush radius is a fraction of the model's size in (0, 1]");
      if (what != "radius" && !(x >= 0 && x <= 1)) fail("brush " + what + " lies in [0, 1]");
      (what == "radius" ? brush.radius : what == "strength" ? brush.strength : brush.value) = x;
    } else if (what == "mirror") {
      brush.mirror = script_on_off(st, 1, file_);
    } else if (what == "lock" || what == "unlock") {
      const int bone = script_integer(st, 1, file_);
      if (bone < 0 || bone >= static_cast<int>(s.doc.state.skeleton.size())) fail("no bone " + arg);
      brush.locked.erase(std::remove(brush.locked.begin(), brush.locked.end(), bone), brush.locked.end());
      if (what == "lock") brush.locked.push_back(bone);
    } else {
      fail("brush takes mode, falloff, radius, strength, value, mirror, lock or unlock, not \"" + what + "\"");
    }
  }
  else if (v == "set-morph" || v == "key-morph" || v == "unkey-morph") {
    const std::vector<MorphSet>& sets = s.doc.rig->morphs;
    const int set = morph_set_index(sets, st.args[0]);
    if (set < 0)
      throw Error(file_, "line " + std::to_string(st.line),
                  "no mesh with morph targets is named or numbered \"" + st.args[0] + "\" (the rig has " +
                      std::to_string(sets.size()) + ")");
    const int target = morph_target_index(sets[set], st.args[1]);
    if (target < 0)
      throw Error(file_, "line " + std::to_string(st.line),
                  "mesh " + sets[set].name + " has no target named or numbered \"" + st.args[1] + "\" (it has " +
                      std::to_string(sets[set].targets.size()) + ")");
    if (v == "set-morph") s.set_morph(set, target, num(2));
    else if (v == "key-morph") s.key_morph(set, target);
    else s.unkey_morph(set, target);
  }
}

}  // namespace kinema::editor

#include "editor/script.h"

#include <map>
#include <sstream>

#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"

namespace kinema::editor {

namespace {

// verb -> (least, most) argument count
const std::map<std::string, std::pair<int, int>>& verbs() {
  static const std::map<std::string, std::pair<int, int>> table = {
      {"wait-frames", {1, 1}}, {"scrub", {1, 1}}, {"step", {1, 1}}, {"play", {0, 0}}, {"pause", {0, 0}},
      {"jump-start", {0, 0}}, {"jump-end", {0, 0}}, {"select", {1, 1}}, {"set-angles", {4, 4}},
      {"set-limits", {7, 7}}, {"lock", {2, 2}}, {"free", {2, 2}}, {"reset-bone", {1, 1}}, {"reset-pose", {0, 0}},
      {"key-selected", {0, 0}}, {"key-all", {0, 0}}, {"key-ik", {0, 0}}, {"select-key", {2, 3}},
      {"clear-keys", {0, 0}}, {"delete-keys", {0, 0}}, {"move-keys", {1, 1}}, {"interpolation", {2, 2}},
      {"clip-length", {1, 1}}, {"copy-pose", {0, 0}}, {"paste-pose", {0, 0}}, {"add-target", {1, 1}},
      {"remove-target", {1, 1}}, {"pin-target", {2, 2}}, {"orient-target", {2, 2}},
      {"pole-target", {2, 2}}, {"chain-target", {2, 2}}, {"weight-target", {3, 3}}, {"drag-target", {4, 5}}, {"solver", {1, 2}},
      {"undo", {0, 0}}, {"redo", {0, 0}}, {"save", {1, 1}}, {"open", {1, 1}}, {"camera", {3, 3}},
      {"frame-all", {0, 0}}, {"frame-selected", {0, 0}}, {"display", {2, 2}}, {"clip", {1, 1}},
      {"add-clip", {1, 2}}, {"rename-clip", {2, 2}}, {"duplicate-clip", {2, 2}}, {"delete-clip", {1, 1}},
      {"bake", {0, 0}}, {"export", {1, 1}}, {"screenshot", {1, 1}}, {"quit", {0, 0}}};
  return table;
}

double number(const ScriptStep& step, std::size_t i, const std::string& file) {
  try {
    std::size_t used = 0;
    const double v = std::stod(step.args.at(i), &used);
    if (used == step.args[i].size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw Error(file, "line " + std::to_string(step.line), "\"" + step.args.at(i) + "\" is not a number");
}

int integer(const ScriptStep& step, std::size_t i, const std::string& file) {
  const double v = number(step, i, file);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw Error(file, "line " + std::to_string(step.line), "\"" + step.args[i] + "\" is not an integer");
  return static_cast<int>(v);
}

bool on_off(const ScriptStep& step, std::size_t i, const std::string& file) {
  if (step.args.at(i) == "on") return true;
  if (step.args.at(i) == "off") return false;
  throw Error(file, "line " + std::to_string(step.line), "expected on or off, not \"" + step.args[i] + "\"");
}

}  // namespace

std::vector<ScriptStep> parse_script(const std::string& text, const std::string& file) {
  std::vector<ScriptStep> steps;
  std::istringstream lines(text);
  std::string line;
  for (int number_of_line = 1; std::getline(lines, line); ++number_of_line) {
    std::istringstream words(line);
    ScriptStep step;
    step.line = number_of_line;
    if (!(words >> step.verb) || step.verb[0] == '#') continue;
    for (std::string w; words >> w;) step.args.push_back(w);
    const auto it = verbs().find(step.verb);
    if (it == verbs().end()) throw Error(file, "line " + std::to_string(number_of_line), "unknown action \"" + step.verb + "\"");
    const int n = static_cast<int>(step.args.size());
    if (n < it->second.first || n > it->second.second)
      throw Error(file, "line " + std::to_string(number_of_line),
                  "\"" + step.verb + "\" takes " + std::to_string(it->second.first) +
                      (it->second.second != it->second.first ? " to " + std::to_string(it->second.second) : "") +
                      " arguments, not " + std::to_string(n));
    // Numbers are checked now so a typo fails before the window opens.
    for (std::size_t i = 0; i < step.args.size(); ++i) {
      const std::string& a = step.args[i];
      const bool textual = step.verb == "save" || step.verb == "open" || step.verb == "screenshot" ||
                           step.verb == "export" || step.verb == "clip" || (step.verb == "add-clip" && i == 0) ||
                           ((step.verb == "rename-clip" || step.verb == "duplicate-clip") && i == 1) ||
                           (step.verb == "interpolation" && i == 1) || step.verb == "display" ||
                           (step.verb == "solver" && i == 0) || ((step.verb == "pin-target" || step.verb == "orient-target" || step.verb == "pole-target") && i == 1) ||
                           (step.verb == "select-key" && i == 2);
      if (!textual) number(step, i, file);
      if (step.verb == "select-key" && i == 2 && a != "add")
        throw Error(file, "line " + std::to_string(number_of_line), "the third argument of select-key is \"add\"");
    }
    steps.push_back(std::move(step));
  }
  return steps;
}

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
  auto num = [&](std::size_t i) { return number(st, i, file_); };
  auto idx = [&](std::size_t i) { return integer(st, i, file_); };
  auto vec = [&](std::size_t i) { return Eigen::Vector3d(num(i), num(i + 1), num(i + 2)); };
  if (v == "wait-frames") wait_ = std::max(0, idx(0));
  else if (v == "scrub") s.scrub(num(0));
  else if (v == "step") s.step_frames(idx(0));
  else if (v == "play") s.doc.playing = true;
  else if (v == "pause") s.doc.playing = false;
  else if (v == "jump-start") s.jump_to_start();
  else if (v == "jump-end") s.jump_to_end();
  else if (v == "select") s.doc.selected_bone = idx(0) < static_cast<int>(s.doc.state.skeleton.size()) ? idx(0) : -1;
  else if (v == "set-angles") s.execute(set_angles(idx(0), vec(1)));
  else if (v == "set-limits") s.execute(set_limits(idx(0), vec(1), vec(4)));
  else if (v == "lock") {
    const int b = idx(0), a = idx(1);
    if (b < 0 || b >= static_cast<int>(s.shown.size()) || a < 0 || a > 2)
      throw Error(file_, "line " + std::to_string(st.line), "no such bone or axis");
    s.execute(lock_angle(b, a, s.shown[b].xzx[a]));
  } else if (v == "free") s.execute(free_angle(idx(0), idx(1)));
  else if (v == "reset-bone") s.execute(reset_bone(idx(0)));
  else if (v == "reset-pose") s.execute(reset_pose());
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
  else if (v == "pin-target") s.execute(set_target_pinned(idx(0), on_off(st, 1, file_)));
  else if (v == "orient-target") s.orient_target(idx(0), on_off(st, 1, file_));
  else if (v == "pole-target") s.pole_target(idx(0), on_off(st, 1, file_));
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
    const bool on = on_off(st, 1, file_);
    Display& d = s.doc.display;
    const std::string& what = st.args[0];
    if (what == "mesh") d.mesh = on;
    else if (what == "wireframe") d.wireframe = on;
    else if (what == "bones") d.bones = on;
    else if (what == "weights") d.weight_colours = on;
    else if (what == "materials") d.materials = on;
    else if (what == "dqs") d.skinning = on ? SkinningMethod::Dqs : SkinningMethod::Lbs;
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
  } else if (v == "quit") {
    if (host.quit) host.quit();
  }
}

}  // namespace kinema::editor

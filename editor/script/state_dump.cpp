#include "editor/script/state_dump.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "editor/viewport/camera.h"
#include "editor/session/curve_selection.h"
#include "editor/viewport/target_gizmo.h"
#include "kinema/document/document_file.h"

namespace kinema::editor {

using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Medians over logged frames: CPU steps, their sum, GPU skinning, frame time.
json summary(const std::vector<FrameTimings>& log) {
  std::vector<double> a, ik, fk, up, cpu, gpu, frame;
  for (const FrameTimings& t : log) {
    a.push_back(t.animation_ms);
    ik.push_back(t.ik_ms);
    fk.push_back(t.fk_ms);
    up.push_back(t.upload_ms);
    cpu.push_back(t.animation_ms + t.ik_ms + t.fk_ms + t.upload_ms);
    if (t.gpu_skinning_ms >= 0) gpu.push_back(t.gpu_skinning_ms);
    frame.push_back(t.frame_ms);
  }
  const double max_cpu = cpu.empty() ? 0 : *std::max_element(cpu.begin(), cpu.end());
  return {{"frames", log.size()}, {"animation_ms", median(a)}, {"ik_ms", median(ik)}, {"fk_ms", median(fk)},
          {"upload_ms", median(up)}, {"cpu_ms", median(cpu)}, {"cpu_ms_max", max_cpu},
          {"gpu_skinning_ms", median(gpu)}, {"frame_ms", median(frame)}};
}

// Each path's size, its keys and a few points with their pixels, and how often the paths were sampled.
json motion_paths_dump(const Session& s, const ViewRect& rect) {
  json paths = json::array();
  for (const MotionPath& path : s.motion_paths.paths()) {
    json keyed = json::array(), pixels = json::array();
    for (std::size_t k = 0; k < path.keyed.size(); ++k)
      if (path.keyed[k]) keyed.push_back(k);
    for (const Eigen::Vector3d& p : path.points) {
      Eigen::Vector2d px(-1, -1);
      project_to_pixel(s.doc.camera, rect, p, px);
      pixels.push_back({px.x(), px.y()});
    }
    paths.push_back({{"bone", path.bone}, {"points", path.points.size()}, {"keyed", keyed},
                     {"first", vec(path.points.front())}, {"last", vec(path.points.back())}, {"pixels", pixels}});
  }
  return {{"paths", paths}, {"samplings", s.motion_paths.samplings()}};
}

}  // namespace

std::string state_dump(const Session& s, const UiState& ui, const DumpExtras& extras) {
  const Document& d = s.doc;
  const ViewRect rect = extras.rect;
  json root;
  root["document"] = json::parse(document_to_json(d, d.path.empty() ? d.rig->path + ".kinema" : d.path));
  root["path"] = d.path;
  root["time"] = d.time;
  root["playing"] = d.playing;
  root["selected_bone"] = d.selected_bone;
  json keys = json::array();
  for (const KeyRef& k : d.selected_keys) keys.push_back({{"bone", k.bone}, {"time", k.time}});
  root["selected_keys"] = keys;
  json dabs = json::array();
  for (const Eigen::Vector3d& dab : s.last_stroke.dabs) dabs.push_back(vec(dab));
  root["paint"] = {{"on", s.painting},
                   {"brush", {{"mode", static_cast<int>(s.brush.mode)}, {"radius", s.brush.radius},
                              {"strength", s.brush.strength}, {"locked", s.brush.locked}, {"mirror", s.brush.mirror}}},
                   {"last_stroke", {{"bone", s.last_stroke.bone}, {"radius", s.last_stroke.radius}, {"dabs", dabs}}},
                   {"stroking", !s.stroke.dabs.empty()}};
  json handle_pixels = json::array();
  Eigen::Vector3d handles[2];
  if (s.skeleton_handles(handles))
    for (const Eigen::Vector3d& h : handles) {
      Eigen::Vector2d px(-1, -1);
      project_to_pixel(d.camera, rect, h, px);
      handle_pixels.push_back({px.x(), px.y()});
    }
  root["skeleton_edit"] = {{"on", s.editing_skeleton}, {"handle", s.dragged_handle}, {"handle_pixels", handle_pixels},
                           {"pending_joint", s.pending_joint ? vec(*s.pending_joint) : json()}};
  if (s.retarget_source.model)
    root["retarget"] = {{"source", s.retarget_source.path}, {"clip", s.retarget_source.clip}, {"map", s.retarget_source.map}};
  root["undo_depth"] = s.history.undo_depth();
  root["redo_depth"] = s.history.redo_depth();
  root["dirty"] = s.history.dirty();
  json angles = json::array(), tips = json::array(), tip_pixels = json::array();
  for (std::size_t i = 0; i < s.shown.size(); ++i) {
    angles.push_back(vec(s.shown[i].xzx));
    const Eigen::Vector3d tip = s.tip(static_cast<int>(i));
    tips.push_back(vec(tip));
    Eigen::Vector2d px(-1, -1);
    project_to_pixel(d.camera, rect, tip, px);
    tip_pixels.push_back({px.x(), px.y()});
  }
  root["angles"] = angles;
  root["morph_weights"] = shown_morph_weights(d);  // per set, per target, as shown at the playhead
  root["tips"] = tips;
  json targets = json::array();
  for (const IkTarget& t : d.state.targets) {
    Eigen::Vector2d px(-1, -1);
    project_to_pixel(d.camera, rect, t.position, px);
    const Eigen::Vector3d tip = s.tip(t.bone);
    json target = {{"bone", t.bone}, {"position", vec(t.position)}, {"tip", vec(tip)},
                   {"gap", (tip - t.position).norm()}, {"pinned", t.pinned}, {"pixel", {px.x(), px.y()}},
                   {"chain", t.chain}, {"weights", {t.position_weight, t.rotation_weight}},
                   {"orientation", nullptr}, {"pole", nullptr}};
    if (t.oriented) {
      target["orientation"] = {t.orientation(0), t.orientation(1), t.orientation(2), t.orientation(3)};
      const Eigen::Vector4d frame = s.frame_orientation(t.bone);
      target["frame"] = {frame(0), frame(1), frame(2), frame(3)};  // the bone's, to compare
      json grabs = json::array();
      for (int axis = 0; axis < 3; ++axis) {
        Eigen::Vector2d grab(-1, -1);
        ring_grab_pixel(d.camera, rect, t, axis, ring_radius(s.shown), grab);
        grabs.push_back({grab.x(), grab.y()});
      }
      target["ring_pixels"] = grabs;
    }
    if (t.has_pole) {
      Eigen::Vector2d pole_px(-1, -1);
      project_to_pixel(d.camera, rect, t.pole, pole_px);
      target["pole"] = vec(t.pole);
      target["pole_pixel"] = {pole_px.x(), pole_px.y()};
      Eigen::Vector3d root, middle;
      s.chain_joints(t, root, middle);
      Eigen::Vector2d root_px(-1, -1);
      project_to_pixel(d.camera, rect, root, root_px);
      target["root_joint"] = vec(root);
      target["root_pixel"] = {root_px.x(), root_px.y()};
      target["middle_joint"] = vec(middle);
    }
    targets.push_back(target);
  }
  root["targets"] = targets;
  root["ik"] = {{"objective", s.ik_objective}, {"iterations", s.ik_iterations}, {"converged", s.ik_converged},
                {"dragging", s.dragged_target}};
  const FrameTimings& t = s.timings;
  root["timings"] = {{"animation_ms", t.animation_ms}, {"ik_ms", t.ik_ms}, {"fk_ms", t.fk_ms},
                     {"upload_ms", t.upload_ms}, {"gpu_skinning_ms", t.gpu_skinning_ms},
                     {"ghost_skinning_ms", t.ghost_skinning_ms}, {"frame_ms", t.frame_ms}, {"fps", t.fps}};
  root["timing_medians"] = {{"all", summary(s.frame_log)}, {"dragging", summary(s.drag_log)}};
  root["motion_paths"] = motion_paths_dump(s, rect);
  json ghosts = json::array();
  for (const OnionGhost& g : s.ghosts) ghosts.push_back({{"time", g.time}, {"after", g.after}, {"distance", g.distance}});
  root["ghosts"] = ghosts;
  root["frames"] = extras.frames;
  root["script_done"] = extras.script_done;
  root["device"] = ui.device_name;
  root["vertices"] = ui.vertices;
  root["textures"] = {{"pending", ui.textures_from_frame < 0},
                      {"from_frame", ui.textures_from_frame < 0 ? json(nullptr) : json(ui.textures_from_frame)}};
  root["bones"] = s.shown.size();
  root["validation_messages"] = extras.validation_messages;
  root["messages"] = s.messages;
  root["recovery"] = {{"file", ui.recovery_file},
                      {"offered", ui.recovery_offer.empty() ? json(nullptr) : json(ui.recovery_offer)}};
  root["window"] = {{"width", extras.width}, {"height", extras.height}};
  root["input"] = {{"mouse", std::isnan(ui.mouse_x) ? json(nullptr) : json({ui.mouse_x, ui.mouse_y})},
                   {"buttons", {ui.mouse_buttons[0], ui.mouse_buttons[1], ui.mouse_buttons[2]}}};
  root["view_rect"] = {rect.x0, rect.y0, rect.x1, rect.y1};
  json rects = json::object();
  for (const auto& [name, r] : ui.rects) rects[name] = {r.x0, r.y0, r.x1, r.y1};
  json rows = json::object();
  for (const auto& [bone, y] : ui.row_y) rows[std::to_string(bone)] = y;
  json morph_rows = json::object();
  for (const auto& [set, y] : ui.morph_row_y) morph_rows[std::to_string(set)] = y;
  root["ui"] = {{"rects", rects}, {"ruler_x0", ui.ruler_x0}, {"ruler_x1", ui.ruler_x1},
                {"timeline_length", timeline_length(d)}, {"rows", rows}, {"morph_rows", morph_rows},
                {"tip_pixels", tip_pixels},
                {"view_rect", {rect.window_width, rect.window_height, rect.x0, rect.y0, rect.x1, rect.y1}}};
  // The curve view's axes (panels.h: CurveViewState maps time and angle to pixels) and its selected points.
  const CurveViewState& cv = ui.curves;
  json points = json::array();
  for (const CurveKeyRef& p : selected_curve_points(d, d.selected_bone, 7))
    points.push_back({{"bone", p.key.bone}, {"time", p.key.time}, {"channel", p.channel}});
  json morph_points = json::array();
  for (const MorphKeyRef& k : cv.morph_selected)
    morph_points.push_back({{"set", k.set}, {"target", k.target}, {"time", k.time}});
  json drawn_keys = json::array();
  for (const auto& [time, shown] : cv.drawn_keys) drawn_keys.push_back({{"time", time}, {"shown", {shown[0], shown[1], shown[2]}}});
  root["ui"]["curves"] = {{"plot", {cv.plot.x0, cv.plot.y0, cv.plot.x1, cv.plot.y1}}, {"t0", cv.t0}, {"t1", cv.t1},
                          {"v0", cv.v0}, {"v1", cv.v1}, {"channel", cv.channel}, {"selected", points},
                          {"keys", drawn_keys}, {"morph_set", cv.morph_set}, {"morph_selected", morph_points}};
  return root.dump(1) + "\n";
}

}  // namespace kinema::editor

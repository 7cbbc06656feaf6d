// The curve view: the selected bone's angles over the clip (or a morph set's
// weights, morph_curves.cpp, chosen above the plot), edited where they are
// drawn. In a clip read from a file the angles are the file's motion and the
// keys' angles together (ShownAngles): a baked clip shows its motion, and a
// point dragged there gives its key the angles that show the new value.
// Click a key's point to select it (Shift: toggle it), drag on
// empty space to box-select (Shift: add); drag selected points up and down to
// change their values and sideways to retime their keys, snapped to frames
// (Ctrl: free). The wheel zooms time, Ctrl+wheel the angles, middle-drag
// pans, Home frames. The angles a joint limit forbids are shaded.
#include "editor/panels/curve_plot.h"

#include <algorithm>
#include <cmath>

#include "editor/session/curve_selection.h"
#include "kinema/document/shown_angles.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

const ImU32 kColours[3] = {IM_COL32(240, 90, 90, 255), IM_COL32(90, 220, 90, 255), IM_COL32(100, 140, 255, 255)};

// A bit per shown channel.
int shown_channels(const CurveViewState& cv) { return cv.channel < 0 ? 7 : 1 << cv.channel; }

// The selected bone's curves as the plot shows them: the shown angles at
// kCurveSamples steps across the clip and across its visible part, and at
// each key, sampled in one continuous pass so that the keys lie on the curves.
struct BoneCurve {
  bool has_source = false;             // the clip plays a file's motion beneath its keys
  std::vector<double> times;           // ascending
  std::vector<Eigen::Vector3d> values;  // the angles shown at each time
  std::map<double, Eigen::Vector3d> keys;
  std::vector<Eigen::Vector3d> framed;  // the whole clip's samples and the keys: what framing fits
};

BoneCurve bone_curve(const Document& d, const Track& track, double from, double to) {
  const double length = std::max(d.state.clip().length, 1e-6);
  BoneCurve curve;
  for (int i = 0; i <= kCurveSamples; ++i) {
    curve.times.push_back(length * i / kCurveSamples);
    curve.times.push_back(from + (to - from) * i / kCurveSamples);
  }
  for (const Keyframe& k : track.keys) curve.times.push_back(k.first);
  std::sort(curve.times.begin(), curve.times.end());
  curve.times.erase(std::unique(curve.times.begin(), curve.times.end()), curve.times.end());
  const ShownAngles shown(d, d.state.current, track.bone);
  curve.has_source = shown.has_source();
  curve.values = shown.curve(curve.times);
  auto value_at = [&](double t) { return curve.values[std::lower_bound(curve.times.begin(), curve.times.end(), t) - curve.times.begin()]; };
  for (const Keyframe& k : track.keys) {
    curve.keys[k.first] = value_at(k.first);
    curve.framed.push_back(curve.keys[k.first]);
  }
  for (int i = 0; i <= kCurveSamples; ++i) curve.framed.push_back(value_at(length * i / kCurveSamples));
  return curve;
}

// The axes fit the clip and the shown angles (curves and keys) with a margin.
void frame_curves(CurveViewState& cv, const BoneCurve& curve, double length) {
  const int channels = shown_channels(cv);
  double lo = 1e300, hi = -1e300;
  for (const Eigen::Vector3d& v : curve.framed)
    for (int c = 0; c < 3; ++c)
      if (channels >> c & 1) {
        lo = std::min(lo, v[c]);
        hi = std::max(hi, v[c]);
      }
  fit_curve_axes(cv, lo, hi, length);
}

double value_of(const BoneCurve& curve, const CurveKeyRef& p) {
  const auto key = curve.keys.find(p.key.time);
  return key == curve.keys.end() ? 0.0 : key->second[p.channel];
}

// The key values that show `shown` (a value per selected angle) at each key,
// moved by dt: with a file's motion beneath, every angle of each key, as the
// motion may turn all three.
std::vector<KeyValue> key_values(const Document& d, int bone, const std::vector<KeyValue>& shown,
                                 const std::vector<Keyframe>& key_angles, const std::map<double, Eigen::Vector3d>& drawn,
                                 double dt) {
  const ShownAngles angles(d, d.state.current, bone);
  std::vector<KeyValue> values;
  for (const Keyframe& key : key_angles) {
    const auto at = drawn.find(key.first);
    Eigen::Vector3d wanted = at == drawn.end() ? key.second : at->second;
    for (const KeyValue& v : shown)
      if (v.point.key.time == key.first) wanted[v.point.channel] = v.value;
    const Eigen::Vector3d a = angles.key_angles(key.first + dt, wanted, key.second);
    for (int c = 0; c < 3; ++c) {
      // Without a file's motion an angle shows itself: the others stay as they are.
      const bool edited = std::any_of(shown.begin(), shown.end(), [&](const KeyValue& v) {
        return v.point.key.time == key.first && v.point.channel == c;
      });
      if (edited || angles.has_source()) values.push_back({{{bone, key.first + dt}, c}, a[c]});
    }
  }
  return values;
}

// Each selected key's own angles, once per key.
std::vector<Keyframe> key_angles_of(const Track& track, const std::vector<CurveKeyRef>& points) {
  std::vector<Keyframe> keys;
  for (const Keyframe& k : track.keys)
    if (std::any_of(points.begin(), points.end(), [&](const CurveKeyRef& p) { return p.key.time == k.first; }))
      keys.push_back(k);
  return keys;
}

// Channel toggles and the typed value of the selected points; true when a
// typed value was set (which replaces the document's state).
bool header(Session& s, UiState& ui, const Track& track, const BoneCurve& curve) {
  Document& d = s.doc;
  CurveViewState& cv = ui.curves;
  const char* const names[4] = {"all", kAngleNames[0], kAngleNames[1], kAngleNames[2]};
  const char* const ids[4] = {"all", "0", "1", "2"};
  for (int c = -1; c < 3; ++c) {
    if (c >= 0) ImGui::SameLine();
    if (ImGui::RadioButton((std::string(names[c + 1]) + "##curves").c_str(), cv.channel == c)) {
      cv.channel = c;
      cv.framed_bone = -1;  // reframe for the angles now shown
    }
    note(ui, std::string("curves.channel.") + ids[c + 1]);
  }
  const std::vector<CurveKeyRef> selected = selected_curve_points(d, track.bone, shown_channels(cv));
  ImGui::SameLine();
  if (selected.empty()) {
    ImGui::TextDisabled("no key selected");
    return false;
  }
  double value = value_of(curve, selected.front());
  ImGui::SetNextItemWidth(70);
  const bool typed = ImGui::InputDouble("value##curves", &value, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue);
  if (typed) {
    std::vector<KeyValue> shown;
    for (const CurveKeyRef& p : selected) shown.push_back({p, value});
    s.execute(set_key_values(key_values(d, track.bone, shown, key_angles_of(track, selected), curve.keys, 0),
                             selected.size() == 1 ? "Set key value" : "Set " + std::to_string(selected.size()) + " key values"));
  }
  note(ui, "curves.value");
  if (selected.size() > 1) {
    ImGui::SameLine();
    ImGui::TextDisabled("(%zu)", selected.size());
  }
  return typed;
}

// Each frame of a key drag replaces the last one (one undo step): the keys
// move by dt and the dragged angles take their first values plus dv.
void apply_drag(Session& s, CurveViewState& cv, double dt, double dv) {
  std::vector<KeyValue> shown;
  for (const KeyValue& o : cv.drag_origin) shown.push_back({o.point, o.value + dv});
  const int bone = cv.drag_keys.front().bone;
  const std::vector<KeyValue> values = key_values(s.doc, bone, shown, cv.drag_key_angles, cv.drag_shown, dt);
  const std::string label = "Drag " + std::to_string(shown.size()) + " curve points";
  try {
    s.history.execute(s.doc.state, combine(label, "curve-drag", {move_keys(cv.drag_keys, dt), set_key_values(values)}));
  } catch (const Error&) {
    return;  // over another key: the keys stay where they last fitted until the mouse moves on
  }
  cv.applied_dt = dt;
  cv.applied_dv = dv;
  // The selection follows the keys.
  auto dragged = [&](const KeyRef& k) { return std::find(cv.drag_keys.begin(), cv.drag_keys.end(), k) != cv.drag_keys.end(); };
  Document& d = s.doc;
  d.selected_keys = cv.origin_keys;
  for (KeyRef& k : d.selected_keys)
    if (dragged(k)) k.time += dt;
  d.selected_curve_keys = cv.origin_points;
  for (CurveKeyRef& p : d.selected_curve_keys)
    if (dragged(p.key)) p.key.time += dt;
}

void begin_drag(Session& s, CurveViewState& cv, const Track& track, const BoneCurve& curve, const CurveKeyRef& grabbed,
                ImVec2 mouse) {
  const Document& d = s.doc;
  cv.dragging = true;
  cv.press_x = mouse.x;
  cv.press_y = mouse.y;
  cv.grab_time = grabbed.key.time;
  cv.origin_keys = d.selected_keys;
  cv.origin_points = d.selected_curve_keys;
  cv.drag_origin.clear();
  cv.drag_keys.clear();
  const std::vector<CurveKeyRef> points = selected_curve_points(d, track.bone, shown_channels(cv));
  for (const CurveKeyRef& p : points) {
    cv.drag_origin.push_back({p, value_of(curve, p)});
    if (std::find(cv.drag_keys.begin(), cv.drag_keys.end(), p.key) == cv.drag_keys.end()) cv.drag_keys.push_back(p.key);
  }
  cv.drag_key_angles = key_angles_of(track, points);
  cv.drag_shown = curve.keys;
  cv.applied_dt = cv.applied_dv = 0;
  s.history.end_gesture();
}

}  // namespace

void curve_view(Session& s, UiState& ui, ImVec2 size) {
  Document& d = s.doc;
  CurveViewState& cv = ui.curves;
  ImGui::BeginChild("curves", size, true, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  cv.hovered = ImGui::IsWindowHovered();
  // What the curves show: the selected bone's angles, or one morph set's weights.
  const int sets = static_cast<int>(d.rig->morphs.size());
  if (cv.morph_set >= sets) cv.morph_set = -1;
  if (sets > 0) {
    if (ImGui::RadioButton("angles##curves", cv.morph_set < 0)) cv.morph_set = -1;
    note(ui, "curves.source.angles");
    for (int set = 0; set < sets; ++set) {
      ImGui::SameLine();
      if (ImGui::RadioButton((d.rig->morphs[set].name + " weights##curves" + std::to_string(set)).c_str(),
                             cv.morph_set == set)) {
        cv.morph_set = set;
        cv.framed_morph = -1;
      }
      note(ui, "curves.source." + std::to_string(set));
    }
  }
  cv.drawn_keys.clear();
  if (cv.morph_set >= 0) {
    if (cv.dragging) s.history.end_gesture();
    cv.dragging = false;
    morph_curves(s, ui);
    ImGui::EndChild();
    note(ui, "timeline.curves");
    return;
  }
  if (cv.morph_dragging) s.history.end_gesture();
  cv.morph_dragging = false;
  const int bone = d.selected_bone;
  const Track* track = bone >= 0 ? find_track(d.state, bone) : nullptr;
  if (!track) {
    if (cv.dragging) s.history.end_gesture();
    cv.dragging = cv.boxing = false;
    cv.plot = {};
    if (d.state.clip().source >= 0)
      ImGui::TextDisabled("Curves: Bake the clip to edit the file's motion as keys, then select a bone.");
    else
      ImGui::TextDisabled("Curves: select a bone with keys.");
    ImGui::EndChild();
    note(ui, "timeline.curves");
    return;
  }
  prune_curve_selection(d);
  const double length = std::max(d.state.clip().length, 1e-6);
  // Sampled again after an edit, and before drawing when zoom, pan or framing
  // moved the visible part since.
  double sampled_t0 = 0, sampled_t1 = 0;
  auto sample_curve = [&] {
    sampled_t0 = cv.t0;
    sampled_t1 = cv.t1;
    return bone_curve(d, *track, std::clamp(cv.t0, 0.0, length), std::clamp(cv.t1, 0.0, length));
  };
  BoneCurve curve = sample_curve();
  if (header(s, ui, *track, curve)) {
    track = find_track(d.state, bone);  // a typed value replaced the state
    curve = sample_curve();
  }
  const int channels = shown_channels(cv);
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 a = ImGui::GetCursorScreenPos();
  const ImVec2 avail(std::max(1.0f, ImGui::GetContentRegionAvail().x), std::max(1.0f, ImGui::GetContentRegionAvail().y));
  cv.plot = {a.x, a.y, a.x + avail.x, a.y + avail.y};
  if (bone != cv.framed_bone || d.state.current != cv.framed_clip) {
    frame_curves(cv, curve, length);
    cv.framed_bone = bone;
    cv.framed_clip = d.state.current;
  }
  ImGui::InvisibleButton("plot", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  note(ui, "curves.plot");
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = io.MousePos;
  const CurvePlot plot{cv};
  auto x_of = [&](double t) { return plot.x_of(t); };
  auto y_of = [&](double v) { return plot.y_of(v); };
  navigate_curve_plot(cv, hovered, [&] { frame_curves(cv, curve, length); });

  // Left press: on a point, select it and start dragging; elsewhere, a box.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const Keyframe* best = nullptr;
    int best_channel = -1;
    float best_d2 = kPickRadius * kPickRadius;
    for (const Keyframe& k : track->keys)
      for (int c = 0; c < 3; ++c) {
        if (!(channels >> c & 1)) continue;
        const float dx = x_of(k.first) - mouse.x, dy = y_of(curve.keys[k.first][c]) - mouse.y;
        if (dx * dx + dy * dy <= best_d2) {
          best_d2 = dx * dx + dy * dy;
          best = &k;
          best_channel = c;
        }
      }
    if (best) {
      const CurveKeyRef point{{bone, best->first}, best_channel};
      if (io.KeyShift)
        toggle_curve_point(d, point);
      else if (!curve_point_selected(d, point))
        select_curve_points(d, {point}, false);
      if (curve_point_selected(d, point)) begin_drag(s, cv, *track, curve, point, mouse);
    } else {
      cv.boxing = true;
      cv.press_x = mouse.x;
      cv.press_y = mouse.y;
    }
  }
  if (cv.dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      double first = length, last = 0, dt = 0, dv = 0;
      for (const KeyRef& k : cv.drag_keys) {
        first = std::min(first, k.time);
        last = std::max(last, k.time);
      }
      curve_drag_delta(cv, mouse, first, last, d.state.clip().length, dt, dv);
      if (dt != cv.applied_dt || dv != cv.applied_dv) {
        apply_drag(s, cv, dt, dv);
        track = find_track(d.state, bone);  // the drag replaced the state
        curve = sample_curve();
      }
    } else {
      cv.dragging = false;
      s.history.end_gesture();
    }
  }
  if (cv.t0 != sampled_t0 || cv.t1 != sampled_t1) curve = sample_curve();
  cv.drawn_keys = curve.keys;
  ImVec2 box0, box1;
  curve_box(cv, mouse, box0, box1);
  if (cv.boxing && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    cv.boxing = false;
    std::vector<CurveKeyRef> inside;
    for (const Keyframe& k : track->keys)
      for (int c = 0; c < 3; ++c) {
        const float x = x_of(k.first), y = y_of(curve.keys[k.first][c]);
        if ((channels >> c & 1) && x >= box0.x && x <= box1.x && y >= box0.y && y <= box1.y)
          inside.push_back({{bone, k.first}, c});
      }
    select_curve_points(d, inside, io.KeyShift);
  }

  // Drawing.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p0(cv.plot.x0, cv.plot.y0), p1(cv.plot.x1, cv.plot.y1);
  draw->PushClipRect(p0, p1, true);
  draw_curve_grid(draw, cv, length);
  // Limits: the angles beyond them shaded in the channel's colour; a locked
  // angle is a line. They bound the keys' angles, which are the curves only
  // without a file's motion beneath.
  const Bone& limits = d.state.skeleton[bone];
  for (int c = 0; c < 3 && !curve.has_source; ++c) {
    if (!(channels >> c & 1)) continue;
    const ImU32 band = (kColours[c] & 0x00FFFFFF) | (40u << 24), edge = (kColours[c] & 0x00FFFFFF) | (140u << 24);
    const double lo = limits.xzx_min[c], hi = limits.xzx_max[c];
    if (lo == hi) {
      draw->AddLine(ImVec2(p0.x, y_of(lo)), ImVec2(p1.x, y_of(lo)), edge, 1.0f);
      continue;
    }
    if (std::isfinite(lo) && lo > cv.v0) {
      draw->AddRectFilled(ImVec2(p0.x, std::max(p0.y, y_of(lo))), p1, band);
      draw->AddLine(ImVec2(p0.x, y_of(lo)), ImVec2(p1.x, y_of(lo)), edge);
    }
    if (std::isfinite(hi) && hi < cv.v1) {
      draw->AddRectFilled(p0, ImVec2(p1.x, std::min(p1.y, y_of(hi))), band);
      draw->AddLine(ImVec2(p0.x, y_of(hi)), ImVec2(p1.x, y_of(hi)), edge);
    }
  }
  // The curves over the visible part of the clip, then the keys.
  const double from = std::clamp(cv.t0, 0.0, length), to = std::clamp(cv.t1, 0.0, length);
  for (int c = 0; c < 3; ++c) {
    if (!(channels >> c & 1)) continue;
    for (std::size_t i = 0; i + 1 < curve.times.size(); ++i)
      if (curve.times[i + 1] >= from && curve.times[i] <= to)
        draw->AddLine(ImVec2(x_of(curve.times[i]), y_of(curve.values[i][c])),
                      ImVec2(x_of(curve.times[i + 1]), y_of(curve.values[i + 1][c])), kColours[c], 1.5f);
  }
  for (const auto& [time, shown] : curve.keys)
    for (int c = 0; c < 3; ++c) {
      if (!(channels >> c & 1)) continue;
      const ImVec2 at(x_of(time), y_of(shown[c]));
      if (curve_point_selected(d, {{bone, time}, c})) {
        draw->AddCircleFilled(at, 4.5f, IM_COL32(255, 200, 60, 255));
        draw->AddCircle(at, 5.5f, IM_COL32(255, 255, 255, 255));
      } else {
        draw->AddCircleFilled(at, 3.0f, kColours[c]);
      }
    }
  draw->AddLine(ImVec2(x_of(d.time), p0.y), ImVec2(x_of(d.time), p1.y), IM_COL32(255, 80, 80, 255));
  if (cv.boxing) {
    draw->AddRectFilled(box0, box1, IM_COL32(120, 160, 255, 40));
    draw->AddRect(box0, box1, IM_COL32(120, 160, 255, 200));
  }
  draw->AddText(ImVec2(p1.x - 90, p0.y + 2), IM_COL32(200, 200, 200, 255), interpolation_name(track->interpolation));
  draw->PopClipRect();
  ImGui::EndChild();
  note(ui, "timeline.curves");
}

}  // namespace kinema::editor

// The curve view: the selected bone's angles over the clip, edited where they
// are drawn. Click a key's point to select it (Shift: toggle it), drag on
// empty space to box-select (Shift: add); drag selected points up and down to
// change their values and sideways to retime their keys, snapped to frames
// (Ctrl: free). The wheel zooms time, Ctrl+wheel the angles, middle-drag
// pans, Home frames. The angles a joint limit forbids are shaded.
#include "editor/panels/panel_parts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "editor/session/curve_selection.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

constexpr int kSamples = 200;
constexpr float kPickRadius = 6.0f;
const ImU32 kColours[3] = {IM_COL32(240, 90, 90, 255), IM_COL32(90, 220, 90, 255), IM_COL32(100, 140, 255, 255)};

// A bit per shown channel.
int shown_channels(const CurveViewState& cv) { return cv.channel < 0 ? 7 : 1 << cv.channel; }

// The axes fit the clip and the shown angles (curves and keys) with a margin.
void frame_curves(CurveViewState& cv, const Track& track, double length) {
  const int channels = shown_channels(cv);
  double lo = 1e300, hi = -1e300;
  auto take = [&](const Eigen::Vector3d& v) {
    for (int c = 0; c < 3; ++c)
      if (channels >> c & 1) {
        lo = std::min(lo, v[c]);
        hi = std::max(hi, v[c]);
      }
  };
  for (int i = 0; i <= kSamples; ++i) take(sample_track(track, length * i / kSamples));
  for (const Keyframe& k : track.keys) take(k.second);
  if (hi - lo < 1e-6) {
    lo -= 1;
    hi += 1;
  }
  const double pad = 0.1 * (hi - lo);
  cv.v0 = lo - pad;
  cv.v1 = hi + pad;
  cv.t0 = -0.03 * length;
  cv.t1 = length * 1.03;
}

// Scales [a0, a1] about `at`, keeping the span where doubles stay meaningful.
void zoom_axis(double& a0, double& a1, double at, double factor) {
  const double span = (a1 - a0) * factor;
  if (span < 1e-4 || span > 1e6) return;
  a0 = at + (a0 - at) * factor;
  a1 = at + (a1 - at) * factor;
}

// A grid step of 1, 2 or 5 × 10^k that leaves at least min_px pixels between lines.
double grid_step(double span, float pixels, float min_px) {
  double step = std::pow(10.0, std::floor(std::log10(span * min_px / std::max(pixels, 1.0f))));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * step * pixels / span >= min_px) return m * step;
  return 10 * step;
}

double value_of(const Track& track, const CurveKeyRef& p) {
  for (const Keyframe& k : track.keys)
    if (k.first == p.key.time) return k.second[p.channel];
  return 0;
}

// Channel toggles and the typed value of the selected points.
void header(Session& s, UiState& ui, const Track& track) {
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
    return;
  }
  double value = value_of(track, selected.front());
  ImGui::SetNextItemWidth(70);
  if (ImGui::InputDouble("value##curves", &value, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::vector<KeyValue> values;
    for (const CurveKeyRef& p : selected) values.push_back({p, value});
    s.execute(set_key_values(values, selected.size() == 1 ? "Set key value" : "Set " + std::to_string(selected.size()) + " key values"));
  }
  note(ui, "curves.value");
  if (selected.size() > 1) {
    ImGui::SameLine();
    ImGui::TextDisabled("(%zu)", selected.size());
  }
}

// Each frame of a key drag replaces the last one (one undo step): the keys
// move by dt and the dragged angles take their first values plus dv.
void apply_drag(Session& s, CurveViewState& cv, double dt, double dv) {
  std::vector<KeyValue> values;
  for (const KeyValue& o : cv.drag_origin) values.push_back({{{o.point.key.bone, o.point.key.time + dt}, o.point.channel}, o.value + dv});
  const std::string label = "Drag " + std::to_string(values.size()) + " curve points";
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

void begin_drag(Session& s, CurveViewState& cv, const Track& track, const CurveKeyRef& grabbed, ImVec2 mouse) {
  const Document& d = s.doc;
  cv.dragging = true;
  cv.press_x = mouse.x;
  cv.press_y = mouse.y;
  cv.grab_time = grabbed.key.time;
  cv.origin_keys = d.selected_keys;
  cv.origin_points = d.selected_curve_keys;
  cv.drag_origin.clear();
  cv.drag_keys.clear();
  for (const CurveKeyRef& p : selected_curve_points(d, track.bone, shown_channels(cv))) {
    cv.drag_origin.push_back({p, value_of(track, p)});
    if (std::find(cv.drag_keys.begin(), cv.drag_keys.end(), p.key) == cv.drag_keys.end()) cv.drag_keys.push_back(p.key);
  }
  cv.applied_dt = cv.applied_dv = 0;
  s.history.end_gesture();
}

}  // namespace

void curve_view(Session& s, UiState& ui, ImVec2 size) {
  Document& d = s.doc;
  CurveViewState& cv = ui.curves;
  ImGui::BeginChild("curves", size, true, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  cv.hovered = ImGui::IsWindowHovered();
  const int bone = d.selected_bone;
  const Track* track = bone >= 0 ? find_track(d.state, bone) : nullptr;
  if (!track) {
    if (cv.dragging) s.history.end_gesture();
    cv.dragging = cv.boxing = false;
    cv.plot = {};
    ImGui::TextDisabled("Curves: select a bone with keys.");
    ImGui::EndChild();
    note(ui, "timeline.curves");
    return;
  }
  prune_curve_selection(d);
  header(s, ui, *track);
  track = find_track(d.state, bone);  // a typed value replaced the state
  const int channels = shown_channels(cv);
  const double length = std::max(d.state.clip().length, 1e-6);
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 a = ImGui::GetCursorScreenPos();
  const ImVec2 avail(std::max(1.0f, ImGui::GetContentRegionAvail().x), std::max(1.0f, ImGui::GetContentRegionAvail().y));
  cv.plot = {a.x, a.y, a.x + avail.x, a.y + avail.y};
  if (bone != cv.framed_bone || d.state.current != cv.framed_clip) {
    frame_curves(cv, *track, length);
    cv.framed_bone = bone;
    cv.framed_clip = d.state.current;
  }
  ImGui::InvisibleButton("plot", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  note(ui, "curves.plot");
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = io.MousePos;
  auto x_of = [&](double t) { return static_cast<float>(cv.plot.x0 + (t - cv.t0) / (cv.t1 - cv.t0) * (cv.plot.x1 - cv.plot.x0)); };
  auto y_of = [&](double v) { return static_cast<float>(cv.plot.y1 - (v - cv.v0) / (cv.v1 - cv.v0) * (cv.plot.y1 - cv.plot.y0)); };
  auto t_of = [&](float x) { return cv.t0 + (x - cv.plot.x0) / (cv.plot.x1 - cv.plot.x0) * (cv.t1 - cv.t0); };
  auto v_of = [&](float y) { return cv.v0 + (cv.plot.y1 - y) / (cv.plot.y1 - cv.plot.y0) * (cv.v1 - cv.v0); };

  // View: Home frames, the wheel zooms time (Ctrl: the angles) about the mouse, middle-drag pans.
  if (cv.hovered && !typing() && ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) frame_curves(cv, *track, length);
  if (hovered && io.MouseWheel != 0) {
    const double factor = std::pow(0.8, io.MouseWheel);
    if (io.KeyCtrl)
      zoom_axis(cv.v0, cv.v1, v_of(mouse.y), factor);
    else
      zoom_axis(cv.t0, cv.t1, t_of(mouse.x), factor);
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
    const double dt = io.MouseDelta.x * (cv.t1 - cv.t0) / (cv.plot.x1 - cv.plot.x0);
    const double dv = io.MouseDelta.y * (cv.v1 - cv.v0) / (cv.plot.y1 - cv.plot.y0);
    cv.t0 -= dt;
    cv.t1 -= dt;
    cv.v0 += dv;
    cv.v1 += dv;
  }

  // Left press: on a point, select it and start dragging; elsewhere, a box.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const Keyframe* best = nullptr;
    int best_channel = -1;
    float best_d2 = kPickRadius * kPickRadius;
    for (const Keyframe& k : track->keys)
      for (int c = 0; c < 3; ++c) {
        if (!(channels >> c & 1)) continue;
        const float dx = x_of(k.first) - mouse.x, dy = y_of(k.second[c]) - mouse.y;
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
      if (curve_point_selected(d, point)) begin_drag(s, cv, *track, point, mouse);
    } else {
      cv.boxing = true;
      cv.press_x = mouse.x;
      cv.press_y = mouse.y;
    }
  }
  if (cv.dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      double dt = (mouse.x - cv.press_x) * (cv.t1 - cv.t0) / (cv.plot.x1 - cv.plot.x0);
      if (!io.KeyCtrl) dt = snap(cv.grab_time + dt) - cv.grab_time;  // the grabbed key lands on a frame
      double first = length, last = 0;
      for (const KeyRef& k : cv.drag_keys) {
        first = std::min(first, k.time);
        last = std::max(last, k.time);
      }
      dt = std::clamp(dt, -first, d.state.clip().length - last);
      const double dv = (cv.press_y - mouse.y) * (cv.v1 - cv.v0) / (cv.plot.y1 - cv.plot.y0);
      if (dt != cv.applied_dt || dv != cv.applied_dv) apply_drag(s, cv, dt, dv);
      track = find_track(d.state, bone);
    } else {
      cv.dragging = false;
      s.history.end_gesture();
    }
  }
  const ImVec2 box0(std::min(cv.press_x, mouse.x), std::min(cv.press_y, mouse.y));
  const ImVec2 box1(std::max(cv.press_x, mouse.x), std::max(cv.press_y, mouse.y));
  if (cv.boxing && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    cv.boxing = false;
    std::vector<CurveKeyRef> inside;
    for (const Keyframe& k : track->keys)
      for (int c = 0; c < 3; ++c) {
        const float x = x_of(k.first), y = y_of(k.second[c]);
        if ((channels >> c & 1) && x >= box0.x && x <= box1.x && y >= box0.y && y <= box1.y)
          inside.push_back({{bone, k.first}, c});
      }
    select_curve_points(d, inside, io.KeyShift);
  }

  // Drawing.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p0(cv.plot.x0, cv.plot.y0), p1(cv.plot.x1, cv.plot.y1);
  draw->PushClipRect(p0, p1, true);
  draw->AddRectFilled(p0, p1, IM_COL32(28, 28, 32, 255));
  draw->AddRectFilled(p0, ImVec2(x_of(0), p1.y), IM_COL32(18, 18, 20, 255));       // before the clip
  draw->AddRectFilled(ImVec2(x_of(length), p0.y), p1, IM_COL32(18, 18, 20, 255));  // after it
  char text[48];
  const double tstep = grid_step(cv.t1 - cv.t0, p1.x - p0.x, 60);
  for (double t = std::ceil(cv.t0 / tstep) * tstep; t <= cv.t1; t += tstep) {
    draw->AddLine(ImVec2(x_of(t), p0.y), ImVec2(x_of(t), p1.y), IM_COL32(50, 50, 56, 255));
    std::snprintf(text, sizeof text, "%.3g", std::abs(t) < 1e-9 ? 0.0 : t);
    draw->AddText(ImVec2(x_of(t) + 2, p1.y - 14), IM_COL32(120, 120, 120, 255), text);
  }
  const double vstep = grid_step(cv.v1 - cv.v0, p1.y - p0.y, 30);
  for (double v = std::ceil(cv.v0 / vstep) * vstep; v <= cv.v1; v += vstep) {
    draw->AddLine(ImVec2(p0.x, y_of(v)), ImVec2(p1.x, y_of(v)), IM_COL32(50, 50, 56, 255));
    std::snprintf(text, sizeof text, "%.4g", std::abs(v) < 1e-9 ? 0.0 : v);
    draw->AddText(ImVec2(p0.x + 2, y_of(v) - 13), IM_COL32(120, 120, 120, 255), text);
  }
  // Limits: the angles beyond them shaded in the channel's colour; a locked angle is a line.
  const Bone& limits = d.state.skeleton[bone];
  for (int c = 0; c < 3; ++c) {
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
  std::vector<Eigen::Vector3d> values(kSamples + 1);
  for (int i = 0; i <= kSamples; ++i) values[i] = sample_track(*track, from + (to - from) * i / kSamples);
  for (int c = 0; c < 3; ++c) {
    if (!(channels >> c & 1)) continue;
    for (int i = 0; i < kSamples; ++i)
      draw->AddLine(ImVec2(x_of(from + (to - from) * i / kSamples), y_of(values[i][c])),
                    ImVec2(x_of(from + (to - from) * (i + 1) / kSamples), y_of(values[i + 1][c])), kColours[c], 1.5f);
  }
  for (const Keyframe& k : track->keys)
    for (int c = 0; c < 3; ++c) {
      if (!(channels >> c & 1)) continue;
      const ImVec2 at(x_of(k.first), y_of(k.second[c]));
      if (curve_point_selected(d, {{bone, k.first}, c})) {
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

// The curve view's weights: every keyed target of one morph set (the one
// chosen above the plot) as a curve over the clip, in its own colour, edited
// as the angles are. Click a key's point to select it (Shift: toggle it),
// drag on empty space to box-select (Shift: add); drag selected points up and
// down to change their weights and sideways to retime their keys, snapped to
// frames (Ctrl: free), one undo step a drag; type a weight for the selected
// points. The wheel zooms time, Ctrl+wheel the weights, middle-drag pans,
// Home frames. The unit range [0, 1] is shaded as the usual one.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "editor/panels/curve_plot.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

const ImU32 kTargetColours[6] = {IM_COL32(240, 90, 90, 255),  IM_COL32(90, 220, 90, 255),  IM_COL32(100, 140, 255, 255),
                                 IM_COL32(240, 200, 70, 255), IM_COL32(200, 110, 240, 255), IM_COL32(80, 210, 220, 255)};

bool same_key(const MorphKeyRef& a, const MorphKeyRef& b) {
  return a.set == b.set && a.target == b.target && a.time == b.time;
}

bool selected(const CurveViewState& cv, const MorphKeyRef& key) {
  return std::any_of(cv.morph_selected.begin(), cv.morph_selected.end(), [&](const MorphKeyRef& k) { return same_key(k, key); });
}

// The set's tracks in the current clip.
std::vector<const MorphTrack*> set_tracks(const Document& d, int set) {
  std::vector<const MorphTrack*> out;
  for (const MorphTrack& track : d.state.clip().morph_tracks)
    if (track.set == set && !track.keys.empty()) out.push_back(&track);
  return out;
}

// Drops selected keys that no longer exist (undo, another clip).
void prune(const Document& d, CurveViewState& cv) {
  auto exists = [&](const MorphKeyRef& key) {
    const MorphTrack* track = find_morph_track(d.state, key.set, key.target);
    return key.set == cv.morph_set && track &&
           std::any_of(track->keys.begin(), track->keys.end(), [&](const WeightKey& k) { return k.first == key.time; });
  };
  cv.morph_selected.erase(std::remove_if(cv.morph_selected.begin(), cv.morph_selected.end(),
                                         [&](const MorphKeyRef& k) { return !exists(k); }),
                          cv.morph_selected.end());
}

double weight_of(const Document& d, const MorphKeyRef& key) {
  if (const MorphTrack* track = find_morph_track(d.state, key.set, key.target))
    for (const WeightKey& k : track->keys)
      if (k.first == key.time) return k.second;
  return 0.0;
}

// The axes fit the clip and the weights shown, [0, 1] at least.
void frame(CurveViewState& cv, const std::vector<const MorphTrack*>& tracks, double length) {
  double lo = 0.0, hi = 1.0;
  for (const MorphTrack* track : tracks) {
    for (int i = 0; i <= kCurveSamples; ++i) {
      const double w = sample_morph_track(*track, length * i / kCurveSamples);
      lo = std::min(lo, w);
      hi = std::max(hi, w);
    }
  }
  fit_curve_axes(cv, lo, hi, length);
}

// The weight typed for the selected points.
void value_field(Session& s, UiState& ui) {
  CurveViewState& cv = ui.curves;
  ImGui::SameLine();
  if (cv.morph_selected.empty()) {
    ImGui::TextDisabled("no key selected");
    return;
  }
  double value = weight_of(s.doc, cv.morph_selected.front());
  ImGui::SetNextItemWidth(70);
  if (ImGui::InputDouble("weight##curves", &value, 0, 0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::vector<MorphKeyEdit> edits;
    for (const MorphKeyRef& key : cv.morph_selected) edits.push_back({key, key.time, value});
    s.execute(edit_morph_keys(edits, edits.size() == 1 ? "Set key weight" : "Set " + std::to_string(edits.size()) + " key weights"));
  }
  note(ui, "curves.value");
  if (cv.morph_selected.size() > 1) {
    ImGui::SameLine();
    ImGui::TextDisabled("(%zu)", cv.morph_selected.size());
  }
}

// Each frame of a drag replaces the last one (one undo step): the keys move
// by dt and their weights by dv from where they were.
void apply_drag(Session& s, CurveViewState& cv, double dt, double dv) {
  std::vector<MorphKeyEdit> edits;
  for (const MorphKeyEdit& origin : cv.morph_drag_origin) edits.push_back({origin.key, origin.time + dt, origin.weight + dv});
  try {
    s.history.execute(s.doc.state, edit_morph_keys(edits, "Drag " + std::to_string(edits.size()) + " weight keys",
                                                   "morph-curve-drag"));
  } catch (const Error&) {
    return;  // over another key: the keys stay where they last fitted until the mouse moves on
  }
  cv.applied_dt = dt;
  cv.applied_dv = dv;
  cv.morph_selected.clear();
  for (const MorphKeyEdit& edit : edits) cv.morph_selected.push_back({edit.key.set, edit.key.target, edit.time});
}

}  // namespace

void morph_curves(Session& s, UiState& ui) {
  Document& d = s.doc;
  CurveViewState& cv = ui.curves;
  const int set = cv.morph_set;
  const MorphSet& morphs = d.rig->morphs[set];
  prune(d, cv);
  std::vector<const MorphTrack*> tracks = set_tracks(d, set);
  if (tracks.empty()) {
    cv.morph_dragging = cv.boxing = false;
    cv.plot = {};
    ImGui::TextDisabled("Curves: key a target of %s (Morphs panel) to see its weight.", morphs.name.c_str());
    return;
  }
  value_field(s, ui);
  tracks = set_tracks(d, set);  // a typed weight replaced the state
  if (tracks.empty()) return;
  const double length = std::max(d.state.clip().length, 1e-6);
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 a = ImGui::GetCursorScreenPos();
  const ImVec2 avail(std::max(1.0f, ImGui::GetContentRegionAvail().x), std::max(1.0f, ImGui::GetContentRegionAvail().y));
  cv.plot = {a.x, a.y, a.x + avail.x, a.y + avail.y};
  if (set != cv.framed_morph || d.state.current != cv.framed_clip) {
    frame(cv, tracks, length);
    cv.framed_morph = set;
    cv.framed_clip = d.state.current;
    cv.framed_bone = -1;  // the angles reframe when shown again
  }
  ImGui::InvisibleButton("plot", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  note(ui, "curves.plot");
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = io.MousePos;
  const CurvePlot plot{cv};
  navigate_curve_plot(cv, hovered, [&] { frame(cv, tracks, length); });

  // Left press: on a point, select it and start dragging; elsewhere, a box.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    bool found = false;
    MorphKeyRef best;
    float best_d2 = kPickRadius * kPickRadius;
    for (const MorphTrack* track : tracks)
      for (const WeightKey& k : track->keys) {
        const float dx = plot.x_of(k.first) - mouse.x, dy = plot.y_of(k.second) - mouse.y;
        if (dx * dx + dy * dy <= best_d2) {
          best_d2 = dx * dx + dy * dy;
          best = {set, track->target, k.first};
          found = true;
        }
      }
    if (found) {
      if (io.KeyShift && selected(cv, best))
        cv.morph_selected.erase(std::remove_if(cv.morph_selected.begin(), cv.morph_selected.end(),
                                               [&](const MorphKeyRef& k) { return same_key(k, best); }),
                                cv.morph_selected.end());
      else if (io.KeyShift)
        cv.morph_selected.push_back(best);
      else if (!selected(cv, best))
        cv.morph_selected = {best};
      if (selected(cv, best)) {
        cv.morph_dragging = true;
        cv.press_x = mouse.x;
        cv.press_y = mouse.y;
        cv.grab_time = best.time;
        cv.morph_drag_origin.clear();
        for (const MorphKeyRef& key : cv.morph_selected) cv.morph_drag_origin.push_back({key, key.time, weight_of(d, key)});
        cv.applied_dt = cv.applied_dv = 0;
        s.history.end_gesture();
      }
    } else {
      cv.boxing = true;
      cv.press_x = mouse.x;
      cv.press_y = mouse.y;
    }
  }
  if (cv.morph_dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      double first = length, last = 0, dt = 0, dv = 0;
      for (const MorphKeyEdit& origin : cv.morph_drag_origin) {
        first = std::min(first, origin.time);
        last = std::max(last, origin.time);
      }
      curve_drag_delta(cv, mouse, first, last, d.state.clip().length, dt, dv);
      if (dt != cv.applied_dt || dv != cv.applied_dv) apply_drag(s, cv, dt, dv);
      tracks = set_tracks(d, set);
    } else {
      cv.morph_dragging = false;
      s.history.end_gesture();
    }
  }
  ImVec2 box0, box1;
  curve_box(cv, mouse, box0, box1);
  if (cv.boxing && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    cv.boxing = false;
    if (!io.KeyShift) cv.morph_selected.clear();
    for (const MorphTrack* track : tracks)
      for (const WeightKey& k : track->keys) {
        const float x = plot.x_of(k.first), y = plot.y_of(k.second);
        const MorphKeyRef key{set, track->target, k.first};
        if (x >= box0.x && x <= box1.x && y >= box0.y && y <= box1.y && !selected(cv, key)) cv.morph_selected.push_back(key);
      }
  }

  // Drawing: the grid, the unit range, each curve over the visible part of the clip, its keys, its name.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p0(cv.plot.x0, cv.plot.y0), p1(cv.plot.x1, cv.plot.y1);
  draw->PushClipRect(p0, p1, true);
  draw_curve_grid(draw, cv, length);
  draw->AddRectFilled(ImVec2(p0.x, plot.y_of(1.0)), ImVec2(p1.x, plot.y_of(0.0)), IM_COL32(255, 255, 255, 10));
  const double from = std::clamp(cv.t0, 0.0, length), to = std::clamp(cv.t1, 0.0, length);
  float label_y = p0.y + 2;
  for (const MorphTrack* track : tracks) {
    const ImU32 colour = kTargetColours[track->target % 6];
    double previous = sample_morph_track(*track, from);
    for (int i = 1; i <= kCurveSamples; ++i) {
      const double t0 = from + (to - from) * (i - 1) / kCurveSamples, t1 = from + (to - from) * i / kCurveSamples;
      const double w = sample_morph_track(*track, t1);
      draw->AddLine(ImVec2(plot.x_of(t0), plot.y_of(previous)), ImVec2(plot.x_of(t1), plot.y_of(w)), colour, 1.5f);
      previous = w;
    }
    for (const WeightKey& k : track->keys) {
      const ImVec2 at(plot.x_of(k.first), plot.y_of(k.second));
      if (selected(cv, {set, track->target, k.first})) {
        draw->AddCircleFilled(at, 4.5f, IM_COL32(255, 200, 60, 255));
        draw->AddCircle(at, 5.5f, IM_COL32(255, 255, 255, 255));
      } else {
        draw->AddCircleFilled(at, 3.0f, colour);
      }
    }
    char text[96];
    std::snprintf(text, sizeof text, "%s (%s)", morphs.targets[track->target].name.c_str(),
                  interpolation_name(track->interpolation));
    draw->AddText(ImVec2(p1.x - 160, label_y), colour, text);
    label_y += 14;
  }
  draw->AddLine(ImVec2(plot.x_of(d.time), p0.y), ImVec2(plot.x_of(d.time), p1.y), IM_COL32(255, 80, 80, 255));
  if (cv.boxing) {
    draw->AddRectFilled(box0, box1, IM_COL32(120, 160, 255, 40));
    draw->AddRect(box0, box1, IM_COL32(120, 160, 255, 200));
  }
  draw->PopClipRect();
}

}  // namespace kinema::editor

// The dope sheet: one row of keys per animated bone, scrubbing, selection and
// retiming drags; below the bones, one row per mesh with morph targets whose
// diamonds mark the times any of its targets is keyed (read-only: the Morphs
// panel keys and unkeys them).
#include "editor/panels/panel_parts.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "kinema/runtime/error.h"

namespace kinema::editor {

void dope_sheet(Session& s, UiState& ui, ImVec2 size) {
  Document& d = s.doc;
  ImGui::BeginChild("dopesheet", size, true);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const double length = std::max(timeline_length(d), 1e-6);
  const float x0 = origin.x + kNamesWidth, x1 = origin.x + width - 8;
  ui.ruler_x0 = x0;
  ui.ruler_x1 = x1;
  const TimeAxis axis{x0, x1, length};

  // Ruler with frame ticks and the playhead; dragging on it scrubs.
  draw->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x1, origin.y + kRulerHeight), IM_COL32(50, 50, 58, 255));
  const double step = length > 20 ? 1.0 : length > 4 ? 0.5 : length > 1 ? 0.1 : 1.0 / kFrameRate;
  for (double t = 0; t <= length + 1e-9; t += step) {
    const float x = axis.x(t);
    draw->AddLine(ImVec2(x, origin.y + kRulerHeight * 0.5f), ImVec2(x, origin.y + kRulerHeight), IM_COL32(150, 150, 150, 255));
  }
  char label[32];
  std::snprintf(label, sizeof label, "%.2f s", length);
  draw->AddText(ImVec2(x1 - 50, origin.y + 2), IM_COL32(200, 200, 200, 255), label);
  ruler_markers(s, ui, axis, origin.y);
  ImGui::SetCursorScreenPos(ImVec2(x0, origin.y));
  ImGui::InvisibleButton("ruler", ImVec2(std::max(1.0f, x1 - x0), kRulerHeight));
  note(ui, "timeline.ruler");
  if (ruler_preview_drag(s, ui, axis)) {
    ui.scrubbing = false;
  } else if (ImGui::IsItemActive()) {
    ui.scrubbing = true;
    d.playing = false;
    s.scrub(axis.time(ImGui::GetIO().MousePos.x));
  } else {
    ui.scrubbing = false;
  }

  // One row per bone; keys as diamonds.
  ui.row_y.clear();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  bool clicked_key = false;
  float y = origin.y + kRulerHeight + 2;
  for (std::size_t b = 0; b < d.state.skeleton.size(); ++b, y += kRowHeight) {
    const int bone = static_cast<int>(b);
    const float cy = y + kRowHeight * 0.5f;
    ui.row_y[bone] = cy;
    if (bone == d.selected_bone)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(x1, y + kRowHeight), IM_COL32(60, 70, 100, 255));
    draw->AddText(ImVec2(origin.x + 4, y + 2), IM_COL32(220, 220, 220, 255), bone_label(d, bone).c_str());
    draw->AddLine(ImVec2(x0, y + kRowHeight), ImVec2(x1, y + kRowHeight), IM_COL32(45, 45, 45, 255));
    const Track* track = find_track(d.state, bone);
    if (!track) continue;
    for (const Keyframe& key : track->keys) {
      const float x = axis.x(key.first);
      const bool selected = std::count(d.selected_keys.begin(), d.selected_keys.end(), KeyRef{bone, key.first}) > 0;
      const float r = 5.0f;
      draw->AddQuadFilled(ImVec2(x, cy - r), ImVec2(x + r, cy), ImVec2(x, cy + r), ImVec2(x - r, cy),
                          selected ? IM_COL32(255, 200, 60, 255) : IM_COL32(200, 200, 200, 255));
      if (ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && std::abs(mouse.x - x) <= r + 2 &&
          std::abs(mouse.y - cy) <= r + 2 && !clicked_key) {
        clicked_key = true;
        const KeyRef ref{bone, key.first};
        if (ImGui::GetIO().KeyShift || ImGui::GetIO().KeyCtrl)
          s.select_key(ref, true);
        else if (!selected)
          s.select_key(ref, false);
        d.selected_bone = bone;
        ui.dragging_keys = true;
        ui.key_drag_origin_x = mouse.x;
        ui.key_drag_origin = d.selected_keys;
        ui.key_drag_origin_points = d.selected_curve_keys;
        ui.key_drag_applied = 0;
        s.history.end_gesture();
      }
    }
  }
  ui.morph_row_y.clear();
  for (std::size_t set = 0; set < d.rig->morphs.size(); ++set, y += kRowHeight) {
    const float cy = y + kRowHeight * 0.5f;
    ui.morph_row_y[static_cast<int>(set)] = cy;
    draw->AddText(ImVec2(origin.x + 4, y + 2), IM_COL32(180, 200, 240, 255), d.rig->morphs[set].name.c_str());
    draw->AddLine(ImVec2(x0, y + kRowHeight), ImVec2(x1, y + kRowHeight), IM_COL32(45, 45, 45, 255));
    std::set<double> times;
    for (const MorphTrack& track : d.state.clip().morph_tracks)
      if (track.set == static_cast<int>(set))
        for (const WeightKey& key : track.keys) times.insert(key.first);
    for (const double t : times) {
      const float x = axis.x(t), r = 4.0f;
      draw->AddQuadFilled(ImVec2(x, cy - r), ImVec2(x + r, cy), ImVec2(x, cy + r), ImVec2(x - r, cy),
                          IM_COL32(140, 180, 255, 255));
    }
  }
  // Clicking an empty row selects its bone and clears the key selection.
  if (!clicked_key && ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) &&
      mouse.y > origin.y + kRulerHeight) {
    const int row = static_cast<int>((mouse.y - origin.y - kRulerHeight - 2) / kRowHeight);
    if (row >= 0 && row < static_cast<int>(d.state.skeleton.size())) d.selected_bone = row;
    if (!ImGui::GetIO().KeyShift) d.selected_keys.clear();
  }
  // Dragging keys retimes them together, snapped to frames.
  if (ui.dragging_keys) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const double dt = snap((mouse.x - ui.key_drag_origin_x) / (x1 - x0) * length);
      if (dt != ui.key_drag_applied) {
        bool valid = true;
        for (const KeyRef& k : ui.key_drag_origin) valid &= k.time + dt >= 0 && k.time + dt <= d.state.clip().length;
        if (valid) {
          try {
            s.history.execute(d.state, move_keys(ui.key_drag_origin, dt));
            d.selected_keys = ui.key_drag_origin;
            for (KeyRef& k : d.selected_keys) k.time += dt;
            d.selected_curve_keys = ui.key_drag_origin_points;  // the angles narrowed in the curves move along
            for (CurveKeyRef& p : d.selected_curve_keys) p.key.time += dt;
            ui.key_drag_applied = dt;
          } catch (const Error&) {
            // Over another key: the keys stay where they last fitted until the mouse moves on.
          }
        }
      }
    } else {
      ui.dragging_keys = false;
      s.history.end_gesture();
    }
  }
  draw_timeline_overlays(s, axis, origin.y, y);
  const float px = axis.x(d.time);
  draw->AddLine(ImVec2(px, origin.y), ImVec2(px, y), IM_COL32(255, 80, 80, 255), 2.0f);
  ImGui::SetCursorScreenPos(ImVec2(origin.x, y));
  ImGui::Dummy(ImVec2(1, 1));
  ImGui::EndChild();
  note(ui, "timeline.dopesheet");
}

}  // namespace kinema::editor

// The timeline's habits on the ruler and in the transport: the preview range
// (typed in the transport, or Ctrl-dragged on the ruler), markers (drawn on
// the ruler; dragged, renamed and deleted there), and the autokey toggle.
#include "editor/panels/panel_parts.h"

#include <algorithm>
#include <cstdio>

namespace kinema::editor {

namespace {

// Times under the mouse snap to frames, as key drags do, and stay in the clip.
double frame_at(const TimeAxis& axis, float x) { return std::clamp(snap(axis.time(x)), 0.0, axis.length); }

}  // namespace

float TimeAxis::x(double t) const { return static_cast<float>(x0 + (t / length) * (x1 - x0)); }

double TimeAxis::time(float x) const { return std::clamp((x - x0) / (x1 - x0) * length, 0.0, length); }

void timeline_tools(Session& s, UiState& ui) {
  Document& d = s.doc;
  const bool autokey = d.autokey;
  if (autokey) ImGui::PushStyleColor(ImGuiCol_Button, IM_COL32(170, 40, 40, 255));
  if (ImGui::Button("autokey")) d.autokey = !d.autokey;
  if (autokey) ImGui::PopStyleColor();
  note(ui, "timeline.autokey");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Every pose edit keys its bones at the playhead");
  ImGui::SameLine();
  // The range's ends: typing one sets the range, the other end kept (the clip's when there is no range yet).
  double start = 0, end = 0;
  playback_range(d, start, end);
  ImGui::TextUnformatted("preview");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  const bool start_typed = ImGui::InputDouble("from", &start, 0, 0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue);
  note(ui, "timeline.preview.start");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  const bool end_typed = ImGui::InputDouble("to", &end, 0, 0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue);
  note(ui, "timeline.preview.end");
  if (start_typed || end_typed) s.execute(set_preview_range(start, end));
  if (d.state.clip().preview.on) {  // read after the edit, which replaces the state
    ImGui::SameLine();
    const bool clear = ImGui::Button("clear##preview");
    note(ui, "timeline.preview.clear");
    if (clear) s.execute(clear_preview_range());
  }
  ImGui::SameLine();
  ImGui::TextDisabled("%zu markers (M adds one at the playhead)", d.state.clip().markers.size());
}

void ruler_markers(Session& s, UiState& ui, const TimeAxis& axis, float top) {
  // A copy: the edits below replace the state that a reference would point into.
  const std::vector<Marker> markers = s.doc.state.clip().markers;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const int m = static_cast<int>(i);
    const float x = axis.x(markers[i].time), bottom = top + kRulerHeight;
    const bool dragged = ui.dragged_marker == m;
    const ImU32 colour = dragged ? IM_COL32(255, 220, 120, 255) : IM_COL32(230, 230, 230, 255);
    draw->AddTriangleFilled(ImVec2(x - 5, bottom - 8), ImVec2(x + 5, bottom - 8), ImVec2(x, bottom), colour);
    draw->AddText(ImVec2(x + 6, top + 1), colour, markers[i].name.c_str());
    // Before the ruler's own button, so that the marker gets the mouse.
    ImGui::SetCursorScreenPos(ImVec2(x - 6, top));
    ImGui::InvisibleButton(("marker##" + std::to_string(m)).c_str(), ImVec2(12, kRulerHeight));
    note(ui, "timeline.marker." + markers[i].name);
    if (ImGui::IsItemActivated()) {
      ui.dragged_marker = m;
      s.history.end_gesture();
    }
    if (ImGui::IsItemActive() && dragged) {
      const double t = frame_at(axis, mouse.x);
      if (t != markers[i].time) s.execute(move_marker(m, t, "marker-drag"));
    }
    if (ImGui::IsItemDeactivated()) {
      ui.dragged_marker = -1;
      s.history.end_gesture();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: drag to move, double-click to rename, right-click to delete",
                                                  markers[i].name.c_str());
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      ui.renamed_marker = m;
      std::snprintf(ui.marker_name, sizeof ui.marker_name, "%s", markers[i].name.c_str());
      ImGui::OpenPopup("Rename marker");
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
      ui.renamed_marker = m;
      ImGui::OpenPopup("Marker");
    }
  }
  if (ImGui::BeginPopup("Rename marker")) {
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    if (ImGui::InputText("name", ui.marker_name, sizeof ui.marker_name, ImGuiInputTextFlags_EnterReturnsTrue)) {
      s.execute(rename_marker(ui.renamed_marker, ui.marker_name));
      ImGui::CloseCurrentPopup();
    }
    note(ui, "timeline.marker.rename");
    ImGui::EndPopup();
  }
  if (ImGui::BeginPopup("Marker")) {
    if (ImGui::MenuItem("Rename")) {
      std::snprintf(ui.marker_name, sizeof ui.marker_name, "%s",
                    ui.renamed_marker < static_cast<int>(markers.size()) ? markers[ui.renamed_marker].name.c_str() : "");
      ImGui::CloseCurrentPopup();
      ui.rename_marker_next = true;
    }
    if (ImGui::MenuItem("Delete")) s.execute(delete_marker(ui.renamed_marker));
    ImGui::EndPopup();
  }
  // Opened here, outside the menu, so that closing the menu does not close it.
  if (ui.rename_marker_next) {
    ui.rename_marker_next = false;
    ImGui::OpenPopup("Rename marker");
  }
}

bool ruler_preview_drag(Session& s, UiState& ui, const TimeAxis& axis) {
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActivated()) {
    ui.setting_preview = io.KeyCtrl;
    ui.preview_anchor = frame_at(axis, io.MousePos.x);
    s.history.end_gesture();
  }
  const bool active = ui.setting_preview && ImGui::IsItemActive();
  if (active) {
    const double t = frame_at(axis, io.MousePos.x);
    const double start = std::min(t, ui.preview_anchor), end = std::max(t, ui.preview_anchor);
    const PreviewRange& now = s.doc.state.clip().preview;
    if (start < end && (!now.on || now.start != start || now.end != end))
      s.execute(set_preview_range(start, end, "preview-drag"));
  }
  if (ImGui::IsItemDeactivated() && ui.setting_preview) {
    ui.setting_preview = false;
    s.history.end_gesture();
  }
  return active;
}

void draw_timeline_overlays(const Session& s, const TimeAxis& axis, float top, float bottom) {
  const DocumentClip& clip = s.doc.state.clip();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (const Marker& m : clip.markers) {
    const float x = axis.x(m.time);
    draw->AddLine(ImVec2(x, top + kRulerHeight), ImVec2(x, bottom), IM_COL32(230, 230, 230, 70));
  }
  if (!clip.preview.on) return;
  // Outside the range is shaded, as Blender shades it.
  const float a = axis.x(clip.preview.start), b = axis.x(clip.preview.end);
  const ImU32 shade = IM_COL32(0, 0, 0, 110), edge = IM_COL32(240, 160, 60, 255);
  if (a > axis.x0) draw->AddRectFilled(ImVec2(axis.x0, top), ImVec2(a, bottom), shade);
  if (b < axis.x1) draw->AddRectFilled(ImVec2(b, top), ImVec2(axis.x1, bottom), shade);
  draw->AddLine(ImVec2(a, top), ImVec2(a, bottom), edge);
  draw->AddLine(ImVec2(b, top), ImVec2(b, bottom), edge);
}

}  // namespace kinema::editor

// The timeline window: clip controls, transport, and the dope sheet beside the curves.
#include "editor/panels/panel_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinema::editor {

// The clip being edited, and the clip edits: choose, add, duplicate, rename, delete, bake.
void clip_controls(Session& s, UiState& ui) {
  // Copies, not references into the clip: each button below may execute a
  // command, which replaces the document's clips.
  const DocumentState& state = s.doc.state;
  const std::string clip_name = state.clip().name;
  const double clip_length = state.clip().length;
  ImGui::SetNextItemWidth(120);
  if (ImGui::BeginCombo("clip", clip_name.c_str())) {
    for (std::size_t k = 0; k < state.clips.size(); ++k) {
      const std::string label = state.clips[k].name + "##clip" + std::to_string(k);
      if (ImGui::Selectable(label.c_str(), static_cast<int>(k) == state.current)) s.choose_clip(static_cast<int>(k));
    }
    ImGui::EndCombo();
  }
  note(ui, "clip.combo");
  ImGui::SameLine();
  if (ImGui::Button("+##clip") && s.execute(add_clip(unused_clip_name(state, "clip"), clip_length))) s.after_clip_change();
  note(ui, "clip.add");
  ImGui::SameLine();
  if (ImGui::Button("dup##clip") && s.execute(duplicate_clip(state.current, unused_clip_name(state, clip_name)))) s.after_clip_change();
  note(ui, "clip.duplicate");
  ImGui::SameLine();
  if (ImGui::Button("del##clip") && s.execute(delete_clip(state.current))) s.after_clip_change();
  note(ui, "clip.delete");
  ImGui::SameLine();
  if (ImGui::Button("rename##clip")) {
    std::snprintf(ui.clip_name, sizeof ui.clip_name, "%s", clip_name.c_str());
    ImGui::OpenPopup("Rename clip");
  }
  if (ImGui::BeginPopup("Rename clip")) {
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    if (ImGui::InputText("name", ui.clip_name, sizeof ui.clip_name, ImGuiInputTextFlags_EnterReturnsTrue)) {
      s.execute(rename_clip(state.current, ui.clip_name));
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (state.clip().source >= 0) {
    ImGui::SameLine();
    if (ImGui::Button("Bake")) s.bake_current_clip();
    note(ui, "clip.bake");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Keys on every bone the glTF motion moves, at its key times: playback stays exact");
  }
}

void transport(Session& s, UiState& ui) {
  Document& d = s.doc;
  if (ImGui::Button("|<")) s.jump_to_start();
  ImGui::SameLine();
  if (ImGui::Button("<")) s.step_frames(-1);
  ImGui::SameLine();
  if (ImGui::Button(d.playing ? "pause" : "play")) s.toggle_play();
  note(ui, "timeline.play");
  ImGui::SameLine();
  if (ImGui::Button(">")) s.step_frames(1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.jump_to_end();
  ImGui::SameLine();
  ImGui::Checkbox("loop", &d.loop);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60);
  ImGui::DragScalar("speed", ImGuiDataType_Double, &d.speed, 0.01f, nullptr, nullptr, "%.2f");
  ImGui::SameLine();
  ImGui::Text("t = %.3f s (frame %d)", d.time, static_cast<int>(std::lround(d.time * kFrameRate)));
  ImGui::SameLine();
  double length = d.state.clip().length;
  ImGui::SetNextItemWidth(70);
  if (ImGui::InputDouble("length", &length, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue))
    s.execute(set_clip_length(length));
  note(ui, "timeline.length");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  clip_controls(s, ui);
  // Interpolation of the selected bone's track.
  const Track* track = d.selected_bone >= 0 ? find_track(d.state, d.selected_bone) : nullptr;
  if (track) {
    const Interpolation current = track->interpolation;  // a choice below replaces the track
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    if (ImGui::BeginCombo("interp.", interpolation_name(current))) {
      for (Interpolation i : {Interpolation::CatmullRom, Interpolation::Linear, Interpolation::Step}) {
        if (ImGui::Selectable(interpolation_name(i), i == current)) s.execute(set_interpolation(d.selected_bone, i));
        note(ui, std::string("timeline.interpolation.") + interpolation_name(i));
      }
      ImGui::EndCombo();
    }
    note(ui, "timeline.interpolation");
  }
}

void timeline(Session& s, UiState& ui, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, height - kTimelineHeight - kStatusHeight), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, kTimelineHeight), ImGuiCond_Always);
  ImGui::Begin("Timeline", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  transport(s, ui);
  timeline_tools(s, ui);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  dope_sheet(s, ui, ImVec2(avail.x * 0.62f, avail.y));
  ImGui::SameLine();
  curve_view(s, ui, ImVec2(0, avail.y));
  ImGui::End();
}

}  // namespace kinema::editor

#include "editor/panels/panels.h"

#include <limits>

#include "editor/panels/panel_parts.h"

namespace kinema::editor {

void status_bar(Session& s, UiState& ui, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, height - kStatusHeight), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, kStatusHeight), ImGuiCond_Always);
  ImGui::Begin("Status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  const FrameTimings& t = s.timings;
  ImGui::Text("%.0f fps | CPU anim %.3f  IK %.3f  FK %.3f  upload %.3f ms | GPU skin %s | %s | %zu vertices, %zu bones%s",
              t.fps, t.animation_ms, t.ik_ms, t.fk_ms, t.upload_ms,
              t.gpu_skinning_ms >= 0 ? (std::to_string(t.gpu_skinning_ms).substr(0, 5) + " ms").c_str() : "n/a",
              ui.device_name.c_str(), ui.vertices, s.doc.state.skeleton.size(), s.history.dirty() ? " | unsaved" : "");
  ImGui::End();
}

ViewRect view_rect(float width, float height) {
  const double top = ImGui::GetFrameHeight();
  return {width, height, kInspectorWidth, top, width, std::max(top + 1.0, double(height - kTimelineHeight - kStatusHeight))};
}

void draw_panels(Session& s, UiState& ui, float width, float height) {
  ui.rects.clear();
  const ImGuiIO& io = ImGui::GetIO();
  const bool pointer = ImGui::IsMousePosValid(&io.MousePos);
  ui.mouse_x = pointer ? io.MousePos.x : std::numeric_limits<float>::quiet_NaN();
  ui.mouse_y = pointer ? io.MousePos.y : std::numeric_limits<float>::quiet_NaN();
  for (int b = 0; b < 3; ++b) ui.mouse_buttons[b] = io.MouseDown[b];
  for (const std::string& path : ui.dropped) s.open(path);
  ui.dropped.clear();
  shortcuts(s, ui);
  menu_bar(s, ui);
  inspector(s, ui, height);
  timeline(s, ui, width, height);
  status_bar(s, ui, width, height);
  path_prompt(s, ui, ui.open_prompt, PathAction::Open);
  path_prompt(s, ui, ui.save_prompt, PathAction::Save);
  path_prompt(s, ui, ui.export_prompt, PathAction::Export);
  path_prompt(s, ui, ui.playblast_prompt, PathAction::Playblast);
  path_prompt(s, ui, ui.retarget_prompt, PathAction::Retarget);
  retarget_window(s, ui);
  draw_quit_prompt(s, ui);
  draw_recovery_prompt(s, ui);
  messages(s);
  viewport(s, ui, width, height);
}

}  // namespace kinema::editor

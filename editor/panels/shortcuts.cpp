// Keyboard shortcuts, outside text fields.
#include "editor/panels/panel_parts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "editor/viewport/camera.h"

namespace kinema::editor {

void shortcuts(Session& s, UiState& ui) {
  const ImGuiIO& io = ImGui::GetIO();
  if (typing()) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (ctrl && pressed(GLFW_KEY_Z)) shift ? s.redo() : s.undo();
  if (ctrl && pressed(GLFW_KEY_Y)) s.redo();
  if (ctrl && pressed(GLFW_KEY_S)) {
    if (s.doc.path.empty()) {
      ui.save_prompt = true;
    } else {
      s.save(s.doc.path);
    }
  }
  if (ctrl && pressed(GLFW_KEY_O)) ui.open_prompt = true;
  if (ctrl && pressed(GLFW_KEY_E)) ui.export_prompt = true;
  if (ctrl && pressed(GLFW_KEY_C)) s.copy_pose();
  if (ctrl && pressed(GLFW_KEY_V)) s.paste_pose();
  if (ctrl && pressed(GLFW_KEY_Q)) ui.quit_prompt = true;
  if (ctrl) return;
  if (pressed(GLFW_KEY_SPACE)) s.toggle_play();
  if (pressed(GLFW_KEY_I)) shift ? s.key_all() : s.key_selected();
  if (pressed(GLFW_KEY_DELETE) || pressed(GLFW_KEY_X)) s.delete_selected_keys();
  if (pressed(GLFW_KEY_F)) s.frame_selected();
  if (pressed(GLFW_KEY_A) || (pressed(GLFW_KEY_HOME) && !ui.curves.hovered)) s.frame_all();  // Home over the curves frames them
  // Blender's timeline keys: Left / Right step a frame, Shift jumps to the
  // playback range's ends; Up / Down jump to the next / previous key.
  if (shift && pressed(GLFW_KEY_RIGHT)) s.jump_to_end();
  if (shift && pressed(GLFW_KEY_LEFT)) s.jump_to_start();
  if (!shift && ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) s.step_frames(1);
  if (!shift && ImGui::IsKeyPressed(GLFW_KEY_LEFT)) s.step_frames(-1);
  if (pressed(GLFW_KEY_UP)) s.jump_to_key(1);
  if (pressed(GLFW_KEY_DOWN)) s.jump_to_key(-1);
  if (pressed(GLFW_KEY_M)) s.add_marker_at_playhead();
  if (io.KeyAlt && pressed(GLFW_KEY_P) && s.doc.state.clip().preview.on) s.execute(clear_preview_range());
  // Keypad orbits and zooms, as the mouse does.
  if (ImGui::IsKeyDown(GLFW_KEY_KP_4)) orbit(s.doc.camera, -5, 0);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_6)) orbit(s.doc.camera, 5, 0);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_8)) orbit(s.doc.camera, 0, 5);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_2)) orbit(s.doc.camera, 0, -5);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_ADD) || ImGui::IsKeyDown(GLFW_KEY_EQUAL)) zoom(s.doc.camera, 0.2);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_SUBTRACT) || ImGui::IsKeyDown(GLFW_KEY_MINUS)) zoom(s.doc.camera, -0.2);
}

}  // namespace kinema::editor

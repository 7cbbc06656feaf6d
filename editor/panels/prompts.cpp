// Modal prompts: a path to open, save or export to, messages, unsaved changes at
// quit, and a recovery file left by an editor that did not quit cleanly.
#include "editor/panels/panel_parts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <filesystem>

namespace kinema::editor {

// The path a prompt starts with: the document's own, or for an export the
// document's (or the rig's) name with a .glb extension (.mp4 for a playblast).
std::string suggested_path(const Session& s, PathAction action) {
  if (action == PathAction::Open) return "";
  if (action == PathAction::Retarget) return s.doc.state.clip().retargeted ? s.doc.state.clip().retargeted->source : "";
  if (action == PathAction::Save) return s.doc.path;
  const std::string base = s.doc.path.empty() ? s.doc.rig->path : s.doc.path;
  return std::filesystem::path(base).replace_extension(action == PathAction::Playblast ? ".mp4" : ".glb").string();
}

void path_prompt(Session& s, UiState& ui, bool& open_flag, PathAction action) {
  static const char* titles[] = {"Open", "Save as", "Export glTF", "Playblast", "Retarget from"};
  static const char* questions[] = {"Open a document or a rig (.kinema, .json, .gltf, .glb, .fbx, .dae, .bvh, .obj, .ply):",
                                    "Save the document (.kinema) as:",
                                    "Export every clip as glTF (.glb binary, or .gltf):",
                                    "Play the clip into a video (.mp4, .gif) or a folder of PNGs:",
                                    "Retarget a clip of (any file Kinema reads) onto this rig:"};
  static const char* names[] = {"open.path", "save.path", "export.path", "playblast.path", "retarget.path"};
  const int a = static_cast<int>(action);
  if (open_flag) {
    ImGui::OpenPopup(titles[a]);
    const std::string suggested = suggested_path(s, action);
    if (!suggested.empty()) std::snprintf(ui.path_buffer, sizeof ui.path_buffer, "%s", suggested.c_str());
    open_flag = false;
  }
  if (!ImGui::BeginPopupModal(titles[a], nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("%s", questions[a]);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(520);
  const bool enter = ImGui::InputText("##path", ui.path_buffer, sizeof ui.path_buffer, ImGuiInputTextFlags_EnterReturnsTrue);
  note(ui, names[a]);
  if (enter || ImGui::Button("OK")) {
    const std::string path = ui.path_buffer;
    if (action == PathAction::Playblast) {
      ui.playblast_path = path;  // rendered on the device once the panels are drawn (editor_app)
      ImGui::CloseCurrentPopup();
    } else if (action == PathAction::Retarget) {
      // The clip being made again: its source, clip and map as it recorded them.
      const std::optional<RetargetRecord>& record = s.doc.state.clip().retargeted;
      if (s.load_retarget_source(path, record && record->source == path ? &*record : nullptr)) ImGui::CloseCurrentPopup();
    } else {
      const bool done = action == PathAction::Open ? s.open(path) : action == PathAction::Save ? s.save(path) : s.export_gltf(path);
      if (done) ImGui::CloseCurrentPopup();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void messages(Session& s) {
  if (s.messages.empty()) return;
  ImGui::OpenPopup("Message");
  if (ImGui::BeginPopupModal("Message", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(560.0f);
    ImGui::TextUnformatted(s.messages.front().c_str());
    ImGui::PopTextWrapPos();
    // A fresh press only, not on the frame it appears: the Return that
    // confirmed a prompt, held or repeating, would dismiss its own result.
    const bool key = !ImGui::IsWindowAppearing() &&
                     (ImGui::IsKeyPressed(GLFW_KEY_ENTER, false) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false));
    if (ImGui::Button("OK") || key) {
      s.messages.erase(s.messages.begin());
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void draw_quit_prompt(Session& s, UiState& ui) {
  if (ui.quit_prompt) {
    ui.quit_prompt = false;
    if (!s.history.dirty()) {
      ui.quit_confirmed = true;
      return;
    }
    ImGui::OpenPopup("Unsaved changes");
  }
  if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("The document has unsaved changes.");
  if (ImGui::Button("Save and quit")) {
    if (s.doc.path.empty()) {
      ImGui::CloseCurrentPopup();
      ui.save_prompt = true;
    } else if (s.save(s.doc.path)) {
      ui.quit_confirmed = true;
      ImGui::CloseCurrentPopup();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Discard and quit")) {
    ui.quit_confirmed = true;
    ImGui::CloseCurrentPopup();
  }
  note(ui, "quit.discard");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void draw_recovery_prompt(Session& s, UiState& ui) {
  // Messages first (a damaged recovery file's among them): one modal at a time.
  if (ui.recovery_offer.empty() || !s.messages.empty()) return;
  ImGui::OpenPopup("Recover unsaved edits");
  if (!ImGui::BeginPopupModal("Recover unsaved edits", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::PushTextWrapPos(560.0f);
  ImGui::TextUnformatted(ui.recovery_summary.c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Recover")) ui.recovery_answer = RecoveryAnswer::Recover;
  note(ui, "recovery.recover");
  ImGui::SameLine();
  if (ImGui::Button("Discard")) ui.recovery_answer = RecoveryAnswer::Discard;
  note(ui, "recovery.discard");
  if (ui.recovery_answer != RecoveryAnswer::None) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace kinema::editor

// The main menu bar: File, Edit and View.
#include "editor/panels/panel_parts.h"

#include "kinema/document/onion_skins.h"


namespace kinema::editor {

// Motion paths and onion skins (display settings, saved with the document, not undo steps).
void animator_view_items(Display& d, UiState& ui) {
  ImGui::Separator();
  ImGui::MenuItem("Motion paths", nullptr, &d.motion_paths);
  note(ui, "menu.view.motion_paths");
  ImGui::MenuItem("Onion skins", nullptr, &d.onion.on);
  note(ui, "menu.view.onion_skins");
  if (ImGui::BeginMenu("Onion skin settings")) {
    OnionSkins& o = d.onion;
    ImGui::SliderInt("count", &o.count, 1, kMaxOnionCount, "%d each side", ImGuiSliderFlags_AlwaysClamp);
    ImGui::SliderInt("step", &o.step, 1, kMaxOnionStep, o.by_keys ? "%d keys" : "%d frames", ImGuiSliderFlags_AlwaysClamp);
    ImGui::Checkbox("step over keys", &o.by_keys);
    float opacity = static_cast<float>(o.opacity);
    if (ImGui::SliderFloat("opacity", &opacity, 0.05f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp)) o.opacity = opacity;
    ImGui::EndMenu();
  }
}

void menu_bar(Session& s, UiState& ui) {
  if (!ImGui::BeginMainMenuBar()) return;
  const bool file_menu = ImGui::BeginMenu("File");
  note(ui, "menu.file");
  if (file_menu) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) ui.open_prompt = true;
    note(ui, "menu.file.open");
    if (ImGui::MenuItem("Save", "Ctrl+S")) s.doc.path.empty() ? void(ui.save_prompt = true) : void(s.save(s.doc.path));
    if (ImGui::MenuItem("Save as...")) ui.save_prompt = true;
    if (ImGui::MenuItem("Export glTF...", "Ctrl+E")) ui.export_prompt = true;
    note(ui, "menu.file.export");
    if (ImGui::MenuItem("Playblast...")) ui.playblast_prompt = true;
    note(ui, "menu.file.playblast");
    if (ImGui::MenuItem("Retarget from...")) ui.retarget_prompt = true;
    note(ui, "menu.file.retarget");
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) ui.quit_prompt = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = "Undo " + s.history.undo_label(), redo = "Redo " + s.history.redo_label();
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, s.history.undo_depth() > 0)) s.undo();
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Shift+Z", false, s.history.redo_depth() > 0)) s.redo();
    ImGui::Separator();
    if (ImGui::MenuItem("Copy pose", "Ctrl+C")) s.copy_pose();
    if (ImGui::MenuItem("Paste pose", "Ctrl+V")) s.paste_pose();
    ImGui::EndMenu();
  }
  const bool view_menu = ImGui::BeginMenu("View");
  note(ui, "menu.view");
  if (view_menu) {
    Display& d = s.doc.display;
    ImGui::MenuItem("Mesh", nullptr, &d.mesh);
    ImGui::MenuItem("Wireframe", nullptr, &d.wireframe);
    ImGui::MenuItem("Bones", nullptr, &d.bones);
    ImGui::MenuItem("Materials", nullptr, &d.materials);
    ImGui::MenuItem("Weight colours", nullptr, &d.weight_colours);
    if (ImGui::MenuItem("Dual quaternion skinning", nullptr, d.skinning == SkinningMethod::Dqs))
      d.skinning = d.skinning == SkinningMethod::Dqs ? SkinningMethod::Lbs : SkinningMethod::Dqs;
    animator_view_items(d, ui);
    ImGui::Separator();
    if (ImGui::MenuItem("Frame selected", "F")) s.frame_selected();
    if (ImGui::MenuItem("Frame all", "A / Home")) s.frame_all();
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

}  // namespace kinema::editor

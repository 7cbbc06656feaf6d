// The inspector's Skeleton section: the edit mode, adding a bone at the
// selected bone's tip, renaming, reparenting, symmetrising and deleting it
// (session.h, skeleton editing).
#include <imgui.h>

#include <cstdio>
#include <string>

#include "editor/panels/panel_parts.h"
#include "kinema/document/commands.h"

namespace kinema::editor {

void skeleton_panel(Session& s, UiState& ui) {
  if (ImGui::Checkbox("Edit the rest skeleton", &s.editing_skeleton) && s.editing_skeleton) s.painting = false;
  note(ui, "skeleton.edit");
  if (!s.editing_skeleton) {
    ImGui::TextDisabled("Move joints and tips, add bones (the rest pose)");
    return;
  }
  ImGui::TextWrapped("Drag the selected bone's joint (white) or tip (orange). Shift+click on the mesh adds a bone "
                     "from its tip to there, inside the mesh.");
  if (ImGui::Button("Add bone at the tip")) s.extrude_selected();
  note(ui, "skeleton.extrude");
  const int b = s.doc.selected_bone;
  if (b < 0 || b >= static_cast<int>(s.doc.state.skeleton.size())) return;
  if (ui.bone_name_of != b) {
    std::snprintf(ui.bone_name, sizeof ui.bone_name, "%s", s.doc.state.skeleton[b].name.c_str());
    ui.bone_name_of = b;
  }
  if (ImGui::InputText("name", ui.bone_name, sizeof ui.bone_name, ImGuiInputTextFlags_EnterReturnsTrue) &&
      ui.bone_name != s.doc.state.skeleton[b].name && !s.execute(rename_bone(b, ui.bone_name)))
    ui.bone_name_of = -1;  // refilled from the document
  // Not noted for the dump: a text field holds the keyboard, and the soak's
  // random clicks on noted widgets would leave it there.
  const Skeleton& k = s.doc.state.skeleton;
  const int parent = k[b].parent;
  if (ImGui::BeginCombo("parent", parent < 0 ? "(none: a root)" : k[parent].name.c_str())) {
    for (int p = -1; p < static_cast<int>(k.size()); ++p) {
      if (p == b) continue;
      ImGui::PushID(p);
      const bool chosen = ImGui::Selectable(p < 0 ? "(none: a root)" : k[p].name.c_str(), p == parent);
      note(ui, "skeleton.parent_item." + std::to_string(p));
      ImGui::PopID();
      if (chosen && p != parent) {
        s.execute(reparent_bone(b, p));
        break;  // the skeleton changed under the loop
      }
    }
    ImGui::EndCombo();
  }
  note(ui, "skeleton.parent");
  if (ImGui::Button("Symmetrise")) s.symmetrise_selected();
  note(ui, "skeleton.symmetrise");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Mirror this bone and the bones under it onto the other side (x = 0), by their .L/.R names");
  if (ImGui::Button("Delete bone")) s.delete_selected_bone();
  note(ui, "skeleton.delete");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Its children go to its parent, and so do its weights (a root's to its first child); its keys go with it");
}

}  // namespace kinema::editor

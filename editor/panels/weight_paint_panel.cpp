// The inspector's Weight paint section: the mode, the brush, and locking the
// selected bone (session.h, Session::Brush).
#include <imgui.h>

#include <algorithm>

#include "editor/panels/panel_parts.h"

namespace kinema::editor {

void weight_paint_panel(Session& s, UiState& ui) {
  if (ImGui::Checkbox("Paint the selected bone's weights", &s.painting) && s.painting) {
    s.doc.display.weight_colours = true;
    s.editing_skeleton = false;
  }
  note(ui, "paint weights");
  Session::Brush& brush = s.brush;
  int mode = static_cast<int>(brush.mode);
  const char* modes[] = {"Add", "Subtract", "Set", "Smooth"};
  if (ImGui::Combo("mode", &mode, modes, 4)) brush.mode = static_cast<BrushMode>(mode);
  int falloff = static_cast<int>(brush.falloff);
  const char* falloffs[] = {"Smooth", "Linear", "Constant"};
  if (ImGui::Combo("falloff", &falloff, falloffs, 3)) brush.falloff = static_cast<BrushFalloff>(falloff);
  float radius = static_cast<float>(brush.radius), strength = static_cast<float>(brush.strength),
        value = static_cast<float>(brush.value);
  if (ImGui::SliderFloat("radius", &radius, 0.005f, 0.5f, "%.3f of the size", ImGuiSliderFlags_Logarithmic)) brush.radius = radius;
  if (ImGui::SliderFloat("strength", &strength, 0.0f, 1.0f)) brush.strength = strength;
  if (brush.mode == BrushMode::Set && ImGui::SliderFloat("value", &value, 0.0f, 1.0f)) brush.value = value;
  ImGui::Checkbox("X-mirror (the other side's bone, by its L/R name)", &brush.mirror);
  const int bone = s.doc.selected_bone;
  if (bone < 0) {
    ImGui::TextDisabled("Select a bone to paint or lock it.");
    return;
  }
  bool locked = std::find(brush.locked.begin(), brush.locked.end(), bone) != brush.locked.end();
  if (ImGui::Checkbox(("Lock " + bone_label(s.doc, bone)).c_str(), &locked)) {
    if (locked)
      brush.locked.push_back(bone);
    else
      brush.locked.erase(std::remove(brush.locked.begin(), brush.locked.end(), bone), brush.locked.end());
  }
}

}  // namespace kinema::editor

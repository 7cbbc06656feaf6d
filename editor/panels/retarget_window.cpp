// The Retarget window, open while a source is loaded (File > Retarget
// from...): the source's clip, the bone map as a combo per bone of the rig,
// and the button that adds the retargeted clip (Session::retarget).
#include <imgui.h>

#include <algorithm>

#include "editor/panels/panel_parts.h"

namespace kinema::editor {

void retarget_window(Session& s, UiState& ui) {
  Session::RetargetSource& from = s.retarget_source;
  if (!from.model) return;
  const Model& source = *from.model;
  ImGui::SetNextWindowPos(ImVec2(kInspectorWidth + 20, 40), ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(420, 480), ImGuiCond_Appearing);
  bool open = true;
  if (ImGui::Begin("Retarget", &open)) {
    ImGui::TextWrapped("From %s", from.path.c_str());
    std::vector<const char*> clips;
    for (const Clip& clip : source.clips) clips.push_back(clip.name.c_str());
    ImGui::Combo("clip", &from.clip, clips.data(), static_cast<int>(clips.size()));
    if (ImGui::Button("Retarget onto this rig")) s.retarget();
    note(ui, "retarget.run");
    ImGui::SameLine();
    ImGui::TextDisabled("(a new clip, one undo step)");
    ImGui::Separator();
    ImGui::TextUnformatted("Bone map: each bone of this rig follows");
    ImGui::BeginChild("bones");
    const Skeleton& bones = s.doc.state.skeleton;
    from.map.resize(bones.size(), -1);  // bones added or deleted since the source was loaded
    for (std::size_t b = 0; b < bones.size(); ++b) {
      const int current = from.map[b];
      const std::string preview = current < 0 ? "(none)" : source.skeleton[current].name;
      ImGui::SetNextItemWidth(200);
      if (ImGui::BeginCombo(bone_label(s.doc, static_cast<int>(b)).c_str(), preview.c_str())) {
        if (ImGui::Selectable("(none)", current < 0)) from.map[b] = -1;
        for (std::size_t k = 0; k < source.skeleton.size(); ++k)
          if (ImGui::Selectable((source.skeleton[k].name + "##" + std::to_string(k)).c_str(), current == int(k))) {
            // A source bone drives one bone: the one that had it lets go.
            std::replace(from.map.begin(), from.map.end(), static_cast<int>(k), -1);
            from.map[b] = static_cast<int>(k);
          }
        ImGui::EndCombo();
      }
    }
    ImGui::EndChild();
  }
  ImGui::End();
  if (!open) s.retarget_source = {};
}

}  // namespace kinema::editor

// The Morphs panel: for each morph set of the rig, one weight slider per
// target (0..1 by dragging; Ctrl+click types any finite weight) and a key
// button that keys the target at the playhead, or deletes its key there when
// it has one. A keyed target is marked [keys], and one whose slider overrides
// its keys is marked [posed] until it is keyed. Widget rectangles are noted
// as morph.slider.<set>.<target> and morph.key.<set>.<target>.
#include "editor/panels/panel_parts.h"

#include <algorithm>

namespace kinema::editor {

namespace {

bool keyed_at(const MorphTrack* track, double t) {
  return track && std::any_of(track->keys.begin(), track->keys.end(), [&](const WeightKey& k) { return k.first == t; });
}

}  // namespace

void morph_panel(Session& s, UiState& ui) {
  const std::vector<MorphSet>& sets = s.doc.rig->morphs;
  const MorphWeights shown = shown_morph_weights(s.doc);
  for (std::size_t set = 0; set < sets.size(); ++set) {
    ImGui::TextDisabled("%s", sets[set].name.c_str());
    for (std::size_t target = 0; target < sets[set].targets.size(); ++target) {
      const int si = static_cast<int>(set), ti = static_cast<int>(target);
      const std::string id = std::to_string(set) + "." + std::to_string(target);
      ImGui::PushID(id.c_str());
      // Read before the widgets: each may execute a command, which replaces
      // the document's tracks, so the pointer is not kept past them.
      const MorphTrack* track = find_morph_track(s.doc.state, si, ti);
      const bool keyed = track != nullptr, here = keyed_at(track, s.doc.time);
      double weight = shown[set][target];
      const double lo = 0.0, hi = 1.0;
      ImGui::SetNextItemWidth(150);
      if (ImGui::SliderScalar("##weight", ImGuiDataType_Double, &weight, &lo, &hi, "%.3f")) s.set_morph(si, ti, weight);
      note(ui, "morph.slider." + id);
      if (ImGui::IsItemDeactivatedAfterEdit()) s.history.end_gesture();
      ImGui::SameLine();
      if (ImGui::SmallButton(here ? "unkey" : "key")) {
        if (here)
          s.unkey_morph(si, ti);
        else
          s.key_morph(si, ti);
      }
      note(ui, "morph.key." + id);
      ImGui::SameLine();
      const bool posed = s.doc.state.morph_posed[set][target] != 0;
      ImGui::Text("%s%s%s", sets[set].targets[target].name.c_str(), keyed ? "  [keys]" : "",
                  posed && keyed ? "  [posed]" : "");
      ImGui::PopID();
    }
  }
}

}  // namespace kinema::editor

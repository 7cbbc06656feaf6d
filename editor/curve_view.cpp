// The curve view: the selected bone's three angles over the clip.
#include "editor/panel_parts.h"

#include <algorithm>
#include <cmath>

namespace kinema::editor {

void curve_view(Session& s, UiState& ui, ImVec2 size) {
  const Document& d = s.doc;
  ImGui::BeginChild("curves", size, true);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 a = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 b(a.x + avail.x, a.y + avail.y);
  const Track* track = d.selected_bone >= 0 ? find_track(d.state, d.selected_bone) : nullptr;
  if (!track) {
    ImGui::TextDisabled("Curves: select a bone with keys.");
    ImGui::EndChild();
    return;
  }
  const double length = std::max(d.state.clip().length, 1e-6);
  constexpr int kSamples = 200;
  std::vector<Eigen::Vector3d> values(kSamples + 1);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= kSamples; ++i) {
    values[i] = sample_track(*track, length * i / kSamples);
    lo = std::min(lo, values[i].minCoeff());
    hi = std::max(hi, values[i].maxCoeff());
  }
  if (hi - lo < 1e-6) {
    lo -= 1;
    hi += 1;
  }
  auto to_screen = [&](double t, double v) {
    return ImVec2(static_cast<float>(a.x + t / length * (b.x - a.x)),
                  static_cast<float>(b.y - 4 - (v - lo) / (hi - lo) * (b.y - a.y - 8)));
  };
  const ImU32 colours[3] = {IM_COL32(240, 90, 90, 255), IM_COL32(90, 220, 90, 255), IM_COL32(100, 140, 255, 255)};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < kSamples; ++i)
      draw->AddLine(to_screen(length * i / kSamples, values[i][c]), to_screen(length * (i + 1) / kSamples, values[i + 1][c]),
                    colours[c], 1.5f);
    for (const Keyframe& k : track->keys) draw->AddCircleFilled(to_screen(k.first, k.second[c]), 3.0f, colours[c]);
  }
  const float px = to_screen(d.time, lo).x;
  draw->AddLine(ImVec2(px, a.y), ImVec2(px, b.y), IM_COL32(255, 80, 80, 255));
  char label[96];
  std::snprintf(label, sizeof label, "%s  [%.1f, %.1f] deg", interpolation_name(track->interpolation), lo, hi);
  draw->AddText(ImVec2(a.x + 4, a.y + 2), IM_COL32(200, 200, 200, 255), label);
  ImGui::EndChild();
  note(ui, "timeline.curves");
}

}  // namespace kinema::editor

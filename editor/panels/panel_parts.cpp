#include "editor/panels/panel_parts.h"

#include <imgui.h>

#include <cmath>

#include "kinema/runtime/euler_angles_to_transform.h"

namespace kinema::editor {

const char* const kAngleNames[3] = {"twist 1", "bend", "twist 2"};

void note(UiState& ui, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ui.rects[name] = {a.x, a.y, b.x, b.y};
}

std::string bone_label(const Document& doc, int bone) {
  const std::string& name = doc.state.skeleton[bone].name;
  return name.empty() ? "bone " + std::to_string(bone) : name;
}

bool typing() { return ImGui::GetIO().WantTextInput; }

double snap(double t) { return std::round(t * kFrameRate) / kFrameRate; }

Eigen::Vector3d direction_of(const Eigen::Vector3d& xzx) {
  return euler_angles_to_transform(xzx).linear() * Eigen::Vector3d::UnitX();
}

glm::vec3 to_glm(const Eigen::Vector3d& v) { return glm::vec3(float(v.x()), float(v.y()), float(v.z())); }

}  // namespace kinema::editor

// The inspector: bone outliner, pose sliders, morph weights (morph_panel.cpp),
// joint limits and IK targets.
#include "editor/panels/panel_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinema/runtime/ik_job.h"

namespace kinema::editor {

void outliner(Session& s, int bone) {
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen | ImGuiTreeNodeFlags_SpanAvailWidth;
  std::vector<int> children;
  for (std::size_t i = 0; i < s.doc.state.skeleton.size(); ++i)
    if (s.doc.state.skeleton[i].parent == bone) children.push_back(static_cast<int>(i));
  if (children.empty()) flags |= ImGuiTreeNodeFlags_Leaf;
  if (s.doc.selected_bone == bone) flags |= ImGuiTreeNodeFlags_Selected;
  const bool open = ImGui::TreeNodeEx(reinterpret_cast<void*>(static_cast<intptr_t>(bone + 1)), flags, "%s%s",
                                      bone_label(s.doc, bone).c_str(), find_track(s.doc.state, bone) ? "  [keys]" : "");
  if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) s.doc.selected_bone = bone;
  if (open) {
    for (int c : children) outliner(s, c);
    ImGui::TreePop();
  }
}

void pose_panel(Session& s, UiState& ui) {
  const int b = s.doc.selected_bone;
  if (b < 0) {
    ImGui::TextDisabled("Click a bone to pose it.");
    return;
  }
  const Bone& bone = s.doc.state.skeleton[b];
  Eigen::Vector3d angles = s.shown[b].xzx;
  bool changed = false, released = false;
  for (int a = 0; a < 3; ++a) {
    ImGui::PushID(a);
    const double lo = std::isfinite(bone.xzx_min[a]) ? bone.xzx_min[a] : -180.0;
    const double hi = std::isfinite(bone.xzx_max[a]) ? bone.xzx_max[a] : 180.0;
    double v = angles[a];
    ImGui::SetNextItemWidth(150);
    if (lo < hi) {
      if (ImGui::SliderScalar("##slider", ImGuiDataType_Double, &v, &lo, &hi, "%.2f")) changed = true;
    } else {
      ImGui::Button("locked", ImVec2(150, 0));
    }
    note(ui, "pose.slider." + std::to_string(a));
    released |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (ImGui::DragScalar(kAngleNames[a], ImGuiDataType_Double, &v, 0.25f, &bone.xzx_min[a], &bone.xzx_max[a], "%.2f",
                          ImGuiSliderFlags_AlwaysClamp))
      changed = true;
    note(ui, "pose.drag." + std::to_string(a));
    released |= ImGui::IsItemDeactivatedAfterEdit();
    angles[a] = v;
    ImGui::PopID();
  }
  if (changed) s.edit_pose(set_angles(b, angles), {b});
  if (released) s.history.end_gesture();
  if (ImGui::Button("Reset bone")) s.edit_pose(reset_bone(b), {b});
  ImGui::SameLine();
  if (ImGui::Button("Reset pose")) s.edit_pose(reset_pose(), s.every_bone());
  ImGui::SameLine();
  if (ImGui::Button("Revert to keys")) s.execute(revert_to_keys());
}

void limits_panel(Session& s, UiState& ui) {
  const int b = s.doc.selected_bone;
  if (b < 0) return;
  for (int a = 0; a < 3; ++a) {
    ImGui::PushID(100 + a);
    ImGui::Text("%-7s", kAngleNames[a]);
    // Read afresh each row: a command executed in an earlier row replaces the
    // document's skeleton, so a reference taken before the loop would dangle.
    Eigen::Vector3d lo = s.doc.state.skeleton[b].xzx_min, hi = s.doc.state.skeleton[b].xzx_max;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    const bool min_edit = ImGui::InputDouble("##min", &lo[a], 0, 0, "%.1f", ImGuiInputTextFlags_EnterReturnsTrue);
    note(ui, "limits.min." + std::to_string(a));
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    const bool max_edit = ImGui::InputDouble("##max", &hi[a], 0, 0, "%.1f", ImGuiInputTextFlags_EnterReturnsTrue);
    note(ui, "limits.max." + std::to_string(a));
    if (min_edit || max_edit) s.execute(set_limits(b, lo, hi));
    ImGui::SameLine();
    if (ImGui::SmallButton("lock")) s.execute(lock_angle(b, a, s.shown[b].xzx[a]));
    note(ui, "limits.lock." + std::to_string(a));
    ImGui::SameLine();
    if (ImGui::SmallButton("free")) s.execute(free_angle(b, a));
    note(ui, "limits.free." + std::to_string(a));
    ImGui::PopID();
  }
}

void ik_panel(Session& s, UiState& ui) {
  if (ImGui::Button("Add target at tip")) s.add_target_at_tip(s.doc.selected_bone);
  note(ui, "ik.add");
  ImGui::SameLine();
  if (ImGui::Button("Key this pose")) s.key_ik_pose();
  note(ui, "ik.key");
  int remove = -1;
  for (std::size_t i = 0; i < s.doc.state.targets.size(); ++i) {
    // A copy: each widget below may execute a command, which replaces the
    // document's targets, so a reference would dangle for the widgets after it.
    const IkTarget t = s.doc.state.targets[i];
    ImGui::PushID(static_cast<int>(i) + 200);
    bool pinned = t.pinned;
    if (ImGui::Checkbox("pin", &pinned)) s.execute(set_target_pinned(static_cast<int>(i), pinned));
    note(ui, "ik.pin." + std::to_string(i));
    ImGui::SameLine();
    const double gap = (s.tip(t.bone) - t.position).norm();
    ImGui::Text("%s  gap %.4f", bone_label(s.doc, t.bone).c_str(), gap);
    ImGui::SameLine();
    if (ImGui::SmallButton("remove")) remove = static_cast<int>(i);
    // Goals beyond the tip: each change is an undo step; a slider drag or a
    // chain edit merges into one per target.
    const std::string n = std::to_string(i);
    bool oriented = t.oriented, poled = t.has_pole;
    if (ImGui::Checkbox("orient", &oriented)) s.orient_target(static_cast<int>(i), oriented);
    note(ui, "ik.orient." + n);
    ImGui::SameLine();
    if (ImGui::Checkbox("pole", &poled)) s.pole_target(static_cast<int>(i), poled);
    note(ui, "ik.pole." + n);
    ImGui::SameLine();
    IkTarget goals = t;
    ImGui::SetNextItemWidth(80);
    if (ImGui::InputInt("chain", &goals.chain) && goals.chain >= 0)
      s.execute(set_target_goals(static_cast<int>(i), goals, "Chain of IK target " + n));
    note(ui, "ik.chain." + n);
    float weights[2] = {static_cast<float>(t.position_weight), static_cast<float>(t.rotation_weight)};
    ImGui::SetNextItemWidth(160);
    if (ImGui::SliderFloat2("weights (position, rotation)", weights, 0.0f, 1.0f)) {
      goals.position_weight = weights[0];
      goals.rotation_weight = weights[1];
      s.execute(set_target_goals(static_cast<int>(i), goals, "Weights of IK target " + n, "weights:" + n));
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) s.history.end_gesture();
    note(ui, "ik.weights." + n);
    ImGui::PopID();
  }
  if (remove >= 0) s.execute(remove_ik_target(remove));
  ImGui::SetNextItemWidth(120);
  if (ImGui::BeginCombo("solver", s.doc.ik_solver.c_str())) {
    for (const std::string& name : kIkSolverNames)
      if (ImGui::Selectable(name.c_str(), name == s.doc.ik_solver)) s.doc.ik_solver = name;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderInt("iterations", &s.doc.ik_iterations, 1, 200);
  ImGui::Text("residual %.3g (%d iterations%s)", std::sqrt(std::max(0.0, s.ik_objective)), s.ik_iterations,
              s.ik_converged ? ", converged" : "");
}

void inspector(Session& s, UiState& ui, float height) {
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kInspectorWidth, height - top - kTimelineHeight - kStatusHeight), ImGuiCond_Always);
  ImGui::Begin("Inspector", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::CollapsingHeader("Outliner", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::BeginChild("outliner", ImVec2(0, 140), true);
    for (std::size_t i = 0; i < s.doc.state.skeleton.size(); ++i)
      if (s.doc.state.skeleton[i].parent < 0) outliner(s, static_cast<int>(i));
    ImGui::EndChild();
  }
  const std::string pose_title = s.doc.selected_bone >= 0 ? "Pose: " + bone_label(s.doc, s.doc.selected_bone) + "###pose" : "Pose###pose";
  if (ImGui::CollapsingHeader(pose_title.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) pose_panel(s, ui);
  if (!s.doc.rig->morphs.empty() && ImGui::CollapsingHeader("Morphs", ImGuiTreeNodeFlags_DefaultOpen)) morph_panel(s, ui);
  if (ImGui::CollapsingHeader("Joint limits", ImGuiTreeNodeFlags_DefaultOpen)) limits_panel(s, ui);
  if (ImGui::CollapsingHeader("Inverse kinematics", ImGuiTreeNodeFlags_DefaultOpen)) ik_panel(s, ui);
  const bool skeleton_open = ImGui::CollapsingHeader("Skeleton");
  note(ui, "inspector.skeleton");
  if (skeleton_open) skeleton_panel(s, ui);
  if (ImGui::CollapsingHeader("Weight paint")) weight_paint_panel(s, ui);
  ImGui::End();
}

}  // namespace kinema::editor

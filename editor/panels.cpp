#include "editor/panels.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "editor/camera.h"
#include "editor/picking.h"
#include "editor/target_gizmo.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/euler_angles_to_transform.h"
#include "kinema/runtime/ik_job.h"

namespace kinema::editor {

namespace {

constexpr float kInspectorWidth = 330.0f;
constexpr float kTimelineHeight = 250.0f;
constexpr float kStatusHeight = 24.0f;
constexpr float kNamesWidth = 110.0f;
constexpr float kRowHeight = 18.0f;
constexpr float kRulerHeight = 20.0f;
const char* kAngleNames[3] = {"twist 1", "bend", "twist 2"};

void note(UiState& ui, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ui.rects[name] = {a.x, a.y, b.x, b.y};
}

std::string bone_label(const Document& doc, int bone) {
  const std::string& name = doc.state.skeleton[bone].name;
  return name.empty() ? "bone " + std::to_string(bone) : name;
}

bool typing() { return ImGui::GetIO().WantTextInput; }

// ---------------------------------------------------------------- menus, shortcuts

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
  if (pressed(GLFW_KEY_A) || pressed(GLFW_KEY_HOME)) s.frame_all();
  if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) s.step_frames(1);
  if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) s.step_frames(-1);
  if (pressed(GLFW_KEY_UP)) s.jump_to_end();
  if (pressed(GLFW_KEY_DOWN)) s.jump_to_start();
  // Keypad orbits and zooms, as the mouse does.
  if (ImGui::IsKeyDown(GLFW_KEY_KP_4)) orbit(s.doc.camera, -5, 0);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_6)) orbit(s.doc.camera, 5, 0);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_8)) orbit(s.doc.camera, 0, 5);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_2)) orbit(s.doc.camera, 0, -5);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_ADD) || ImGui::IsKeyDown(GLFW_KEY_EQUAL)) zoom(s.doc.camera, 0.2);
  if (ImGui::IsKeyDown(GLFW_KEY_KP_SUBTRACT) || ImGui::IsKeyDown(GLFW_KEY_MINUS)) zoom(s.doc.camera, -0.2);
}

void menu_bar(Session& s, UiState& ui) {
  if (!ImGui::BeginMainMenuBar()) return;
  const bool file_menu = ImGui::BeginMenu("File");
  note(ui, "menu.file");
  if (file_menu) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) ui.open_prompt = true;
    if (ImGui::MenuItem("Save", "Ctrl+S")) s.doc.path.empty() ? void(ui.save_prompt = true) : void(s.save(s.doc.path));
    if (ImGui::MenuItem("Save as...")) ui.save_prompt = true;
    if (ImGui::MenuItem("Export glTF...", "Ctrl+E")) ui.export_prompt = true;
    note(ui, "menu.file.export");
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
  if (ImGui::BeginMenu("View")) {
    Display& d = s.doc.display;
    ImGui::MenuItem("Mesh", nullptr, &d.mesh);
    ImGui::MenuItem("Wireframe", nullptr, &d.wireframe);
    ImGui::MenuItem("Bones", nullptr, &d.bones);
    ImGui::MenuItem("Materials", nullptr, &d.materials);
    ImGui::MenuItem("Weight colours", nullptr, &d.weight_colours);
    if (ImGui::MenuItem("Dual quaternion skinning", nullptr, d.skinning == SkinningMethod::Dqs))
      d.skinning = d.skinning == SkinningMethod::Dqs ? SkinningMethod::Lbs : SkinningMethod::Dqs;
    ImGui::Separator();
    if (ImGui::MenuItem("Frame selected", "F")) s.frame_selected();
    if (ImGui::MenuItem("Frame all", "A / Home")) s.frame_all();
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

enum class PathAction { Open, Save, Export };

// The path a prompt starts with: the document's own, or for an export the
// document's (or the rig's) name with a .glb extension.
std::string suggested_path(const Session& s, PathAction action) {
  if (action == PathAction::Open) return "";
  if (action == PathAction::Save) return s.doc.path;
  const std::string base = s.doc.path.empty() ? s.doc.rig->path : s.doc.path;
  return std::filesystem::path(base).replace_extension(".glb").string();
}

void path_prompt(Session& s, UiState& ui, bool& open_flag, PathAction action) {
  static const char* titles[] = {"Open", "Save as", "Export glTF"};
  static const char* questions[] = {"Open a document or a rig (.kinema, .json, .gltf, .glb):",
                                    "Save the document (.kinema) as:",
                                    "Export every clip as glTF (.glb binary, or .gltf):"};
  static const char* names[] = {"open.path", "save.path", "export.path"};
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
    const bool done = action == PathAction::Open ? s.open(path) : action == PathAction::Save ? s.save(path) : s.export_gltf(path);
    if (done) ImGui::CloseCurrentPopup();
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

// ---------------------------------------------------------------- viewport

void viewport(Session& s, UiState& ui, float width, float height) {
  const ViewRect rect = view_rect(width, height);
  ImGuiIO& io = ImGui::GetIO();
  Camera& camera = s.doc.camera;
  const ImVec2 mouse = io.MousePos;
  if (!io.WantCaptureMouse) {
    if (io.MouseWheel != 0) zoom(camera, io.MouseWheel);
    const bool alt = io.KeyAlt;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || (alt && ImGui::IsMouseClicked(ImGuiMouseButton_Left)))
      ui.orbiting = !io.KeyShift;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) || (io.KeyShift && ImGui::IsMouseClicked(ImGuiMouseButton_Right)))
      ui.panning = true;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !alt) {
      // A target, its pole or its rotation ring under the mouse starts a drag
      // (pole and target markers first, rings within 6 pixels after); otherwise
      // the click picks a bone.
      int hit = -1, gizmo = -1;
      double best = 12.0;
      const double radius = ring_radius(s.shown);
      for (std::size_t i = 0; i < s.doc.state.targets.size(); ++i) {
        const IkTarget& t = s.doc.state.targets[i];
        Eigen::Vector2d px;
        const Eigen::Vector2d at(mouse.x, mouse.y);
        if (project_to_pixel(camera, rect, t.position, px) && (px - at).norm() < best) {
          best = (px - at).norm();
          hit = static_cast<int>(i);
          gizmo = -1;
        }
        if (t.has_pole && project_to_pixel(camera, rect, t.pole, px) && (px - at).norm() < best) {
          best = (px - at).norm();
          hit = static_cast<int>(i);
          gizmo = 3;
        }
      }
      for (std::size_t i = 0; hit < 0 && i < s.doc.state.targets.size(); ++i) {
        const IkTarget& t = s.doc.state.targets[i];
        if (!t.oriented) continue;
        const int ring = ring_under_pixel(camera, rect, t, radius, mouse.x, mouse.y);
        if (ring >= 0) {
          hit = static_cast<int>(i);
          gizmo = ring;
        }
      }
      if (hit >= 0) {
        s.begin_drag(hit);
        ui.mouse_drag = true;
        ui.gizmo = gizmo;
        ui.grab_x = mouse.x;
        ui.grab_y = mouse.y;
        ui.grab_start = s.doc.state.targets[hit];
        s.doc.selected_bone = s.doc.state.targets[hit].bone;
      } else {
        Eigen::Vector3d origin, direction;
        pixel_ray(camera, rect, mouse.x, mouse.y, origin, direction);
        s.doc.selected_bone = pick_bone(s.shown, s.T, origin, direction);
      }
    }
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Right) && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) ui.orbiting = false;
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Middle) && !ImGui::IsMouseDown(ImGuiMouseButton_Right)) ui.panning = false;
  if (ui.orbiting) orbit(camera, io.MouseDelta.x, io.MouseDelta.y);
  if (ui.panning) pan(camera, io.MouseDelta.x, io.MouseDelta.y, rect.y1 - rect.y0);
  if (s.dragged_target >= 0 && ui.mouse_drag) {  // scripted drags end themselves
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (ui.gizmo < 0) {
        const Eigen::Vector3d anchor = s.doc.state.targets[s.dragged_target].position;
        s.drag_to(drag_on_view_plane(camera, rect, mouse.x, mouse.y, anchor));
      } else if (ui.gizmo < 3) {
        s.drag_orientation_to(turn_by_ring(camera, rect, ui.grab_start, ui.gizmo, Eigen::Vector2d(ui.grab_x, ui.grab_y),
                                           Eigen::Vector2d(mouse.x, mouse.y)));
      } else {
        s.drag_pole_to(drag_on_view_plane(camera, rect, mouse.x, mouse.y, ui.grab_start.pole));
      }
    } else {
      s.end_drag();
      ui.mouse_drag = false;
    }
  }
}

// ---------------------------------------------------------------- inspector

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
  if (changed) s.execute(set_angles(b, angles));
  if (released) s.history.end_gesture();
  if (ImGui::Button("Reset bone")) s.execute(reset_bone(b));
  ImGui::SameLine();
  if (ImGui::Button("Reset pose")) s.execute(reset_pose());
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
    const IkTarget& t = s.doc.state.targets[i];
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
  if (ImGui::CollapsingHeader("Joint limits", ImGuiTreeNodeFlags_DefaultOpen)) limits_panel(s, ui);
  if (ImGui::CollapsingHeader("Inverse kinematics", ImGuiTreeNodeFlags_DefaultOpen)) ik_panel(s, ui);
  ImGui::End();
}

// ---------------------------------------------------------------- timeline

double snap(double t) { return std::round(t * kFrameRate) / kFrameRate; }

// The clip being edited, and the clip edits: choose, add, duplicate, rename, delete, bake.
void clip_controls(Session& s, UiState& ui) {
  const DocumentState& state = s.doc.state;
  const DocumentClip& clip = state.clip();
  ImGui::SetNextItemWidth(120);
  if (ImGui::BeginCombo("clip", clip.name.c_str())) {
    for (std::size_t k = 0; k < state.clips.size(); ++k) {
      const std::string label = state.clips[k].name + "##clip" + std::to_string(k);
      if (ImGui::Selectable(label.c_str(), static_cast<int>(k) == state.current)) s.choose_clip(static_cast<int>(k));
    }
    ImGui::EndCombo();
  }
  note(ui, "clip.combo");
  auto unused_name = [&](const std::string& stem) {
    for (int n = 1;; ++n) {
      const std::string name = stem + " " + std::to_string(n);
      if (std::none_of(state.clips.begin(), state.clips.end(), [&](const DocumentClip& c) { return c.name == name; }))
        return name;
    }
  };
  ImGui::SameLine();
  if (ImGui::Button("+##clip") && s.execute(add_clip(unused_name("clip"), clip.length))) s.after_clip_change();
  note(ui, "clip.add");
  ImGui::SameLine();
  if (ImGui::Button("dup##clip") && s.execute(duplicate_clip(state.current, unused_name(clip.name)))) s.after_clip_change();
  note(ui, "clip.duplicate");
  ImGui::SameLine();
  if (ImGui::Button("del##clip") && s.execute(delete_clip(state.current))) s.after_clip_change();
  note(ui, "clip.delete");
  ImGui::SameLine();
  if (ImGui::Button("rename##clip")) {
    std::snprintf(ui.clip_name, sizeof ui.clip_name, "%s", clip.name.c_str());
    ImGui::OpenPopup("Rename clip");
  }
  if (ImGui::BeginPopup("Rename clip")) {
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    if (ImGui::InputText("name", ui.clip_name, sizeof ui.clip_name, ImGuiInputTextFlags_EnterReturnsTrue)) {
      s.execute(rename_clip(state.current, ui.clip_name));
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (clip.source >= 0) {
    ImGui::SameLine();
    if (ImGui::Button("Bake")) s.bake_current_clip();
    note(ui, "clip.bake");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Keys on every bone the glTF motion moves, at its key times: playback stays exact");
  }
}

void transport(Session& s, UiState& ui) {
  Document& d = s.doc;
  if (ImGui::Button("|<")) s.jump_to_start();
  ImGui::SameLine();
  if (ImGui::Button("<")) s.step_frames(-1);
  ImGui::SameLine();
  if (ImGui::Button(d.playing ? "pause" : "play")) s.toggle_play();
  note(ui, "timeline.play");
  ImGui::SameLine();
  if (ImGui::Button(">")) s.step_frames(1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.jump_to_end();
  ImGui::SameLine();
  ImGui::Checkbox("loop", &d.loop);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60);
  ImGui::DragScalar("speed", ImGuiDataType_Double, &d.speed, 0.01f, nullptr, nullptr, "%.2f");
  ImGui::SameLine();
  ImGui::Text("t = %.3f s (frame %d)", d.time, static_cast<int>(std::lround(d.time * kFrameRate)));
  ImGui::SameLine();
  double length = d.state.clip().length;
  ImGui::SetNextItemWidth(70);
  if (ImGui::InputDouble("length", &length, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue))
    s.execute(set_clip_length(length));
  note(ui, "timeline.length");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  clip_controls(s, ui);
  // Interpolation of the selected bone's track.
  const Track* track = d.selected_bone >= 0 ? find_track(d.state, d.selected_bone) : nullptr;
  if (track) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    if (ImGui::BeginCombo("interp.", interpolation_name(track->interpolation))) {
      for (Interpolation i : {Interpolation::CatmullRom, Interpolation::Linear, Interpolation::Step})
        if (ImGui::Selectable(interpolation_name(i), i == track->interpolation)) s.execute(set_interpolation(d.selected_bone, i));
      ImGui::EndCombo();
    }
  }
}

void dope_sheet(Session& s, UiState& ui, ImVec2 size) {
  Document& d = s.doc;
  ImGui::BeginChild("dopesheet", size, true);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const double length = std::max(timeline_length(d), 1e-6);
  const float x0 = origin.x + kNamesWidth, x1 = origin.x + width - 8;
  ui.ruler_x0 = x0;
  ui.ruler_x1 = x1;
  auto time_to_x = [&](double t) { return static_cast<float>(x0 + (t / length) * (x1 - x0)); };
  auto x_to_time = [&](float x) { return std::clamp((x - x0) / (x1 - x0) * length, 0.0, length); };

  // Ruler with frame ticks and the playhead; dragging on it scrubs.
  draw->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x1, origin.y + kRulerHeight), IM_COL32(50, 50, 58, 255));
  const double step = length > 20 ? 1.0 : length > 4 ? 0.5 : length > 1 ? 0.1 : 1.0 / kFrameRate;
  for (double t = 0; t <= length + 1e-9; t += step) {
    const float x = time_to_x(t);
    draw->AddLine(ImVec2(x, origin.y + kRulerHeight * 0.5f), ImVec2(x, origin.y + kRulerHeight), IM_COL32(150, 150, 150, 255));
  }
  char label[32];
  std::snprintf(label, sizeof label, "%.2f s", length);
  draw->AddText(ImVec2(x1 - 50, origin.y + 2), IM_COL32(200, 200, 200, 255), label);
  ImGui::SetCursorScreenPos(ImVec2(x0, origin.y));
  ImGui::InvisibleButton("ruler", ImVec2(std::max(1.0f, x1 - x0), kRulerHeight));
  note(ui, "timeline.ruler");
  if (ImGui::IsItemActive()) {
    ui.scrubbing = true;
    d.playing = false;
    s.scrub(x_to_time(ImGui::GetIO().MousePos.x));
  } else {
    ui.scrubbing = false;
  }

  // One row per bone; keys as diamonds.
  ui.row_y.clear();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  bool clicked_key = false;
  float y = origin.y + kRulerHeight + 2;
  for (std::size_t b = 0; b < d.state.skeleton.size(); ++b, y += kRowHeight) {
    const int bone = static_cast<int>(b);
    const float cy = y + kRowHeight * 0.5f;
    ui.row_y[bone] = cy;
    if (bone == d.selected_bone)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(x1, y + kRowHeight), IM_COL32(60, 70, 100, 255));
    draw->AddText(ImVec2(origin.x + 4, y + 2), IM_COL32(220, 220, 220, 255), bone_label(d, bone).c_str());
    draw->AddLine(ImVec2(x0, y + kRowHeight), ImVec2(x1, y + kRowHeight), IM_COL32(45, 45, 45, 255));
    const Track* track = find_track(d.state, bone);
    if (!track) continue;
    for (const Keyframe& key : track->keys) {
      const float x = time_to_x(key.first);
      const bool selected = std::count(d.selected_keys.begin(), d.selected_keys.end(), KeyRef{bone, key.first}) > 0;
      const float r = 5.0f;
      draw->AddQuadFilled(ImVec2(x, cy - r), ImVec2(x + r, cy), ImVec2(x, cy + r), ImVec2(x - r, cy),
                          selected ? IM_COL32(255, 200, 60, 255) : IM_COL32(200, 200, 200, 255));
      if (ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && std::abs(mouse.x - x) <= r + 2 &&
          std::abs(mouse.y - cy) <= r + 2 && !clicked_key) {
        clicked_key = true;
        const KeyRef ref{bone, key.first};
        if (ImGui::GetIO().KeyShift || ImGui::GetIO().KeyCtrl)
          s.select_key(ref, true);
        else if (!selected)
          s.select_key(ref, false);
        d.selected_bone = bone;
        ui.dragging_keys = true;
        ui.key_drag_origin_x = mouse.x;
        ui.key_drag_origin = d.selected_keys;
        ui.key_drag_applied = 0;
        s.history.end_gesture();
      }
    }
  }
  // Clicking an empty row selects its bone and clears the key selection.
  if (!clicked_key && ImGui::IsWindowHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) &&
      mouse.y > origin.y + kRulerHeight) {
    const int row = static_cast<int>((mouse.y - origin.y - kRulerHeight - 2) / kRowHeight);
    if (row >= 0 && row < static_cast<int>(d.state.skeleton.size())) d.selected_bone = row;
    if (!ImGui::GetIO().KeyShift) d.selected_keys.clear();
  }
  // Dragging keys retimes them together, snapped to frames.
  if (ui.dragging_keys) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const double dt = snap((mouse.x - ui.key_drag_origin_x) / (x1 - x0) * length);
      if (dt != ui.key_drag_applied) {
        bool valid = true;
        for (const KeyRef& k : ui.key_drag_origin) valid &= k.time + dt >= 0 && k.time + dt <= d.state.clip().length;
        if (valid) {
          try {
            s.history.execute(d.state, move_keys(ui.key_drag_origin, dt));
            d.selected_keys = ui.key_drag_origin;
            for (KeyRef& k : d.selected_keys) k.time += dt;
            ui.key_drag_applied = dt;
          } catch (const Error&) {
            // Over another key: the keys stay where they last fitted until the mouse moves on.
          }
        }
      }
    } else {
      ui.dragging_keys = false;
      s.history.end_gesture();
    }
  }
  const float px = time_to_x(d.time);
  draw->AddLine(ImVec2(px, origin.y), ImVec2(px, y), IM_COL32(255, 80, 80, 255), 2.0f);
  ImGui::SetCursorScreenPos(ImVec2(origin.x, y));
  ImGui::Dummy(ImVec2(1, 1));
  ImGui::EndChild();
  note(ui, "timeline.dopesheet");
}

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

void timeline(Session& s, UiState& ui, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, height - kTimelineHeight - kStatusHeight), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, kTimelineHeight), ImGuiCond_Always);
  ImGui::Begin("Timeline", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  transport(s, ui);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  dope_sheet(s, ui, ImVec2(avail.x * 0.62f, avail.y));
  ImGui::SameLine();
  curve_view(s, ui, ImVec2(0, avail.y));
  ImGui::End();
}

void status_bar(Session& s, UiState& ui, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(0, height - kStatusHeight), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, kStatusHeight), ImGuiCond_Always);
  ImGui::Begin("Status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  const FrameTimings& t = s.timings;
  ImGui::Text("%.0f fps | CPU anim %.3f  IK %.3f  FK %.3f  upload %.3f ms | GPU skin %s | %s | %zu vertices, %zu bones%s",
              t.fps, t.animation_ms, t.ik_ms, t.fk_ms, t.upload_ms,
              t.gpu_skinning_ms >= 0 ? (std::to_string(t.gpu_skinning_ms).substr(0, 5) + " ms").c_str() : "n/a",
              ui.device_name.c_str(), ui.vertices, s.doc.state.skeleton.size(), s.history.dirty() ? " | unsaved" : "");
  ImGui::End();
}

Eigen::Vector3d direction_of(const Eigen::Vector3d& xzx) {
  return euler_angles_to_transform(xzx).linear() * Eigen::Vector3d::UnitX();
}

glm::vec3 to_glm(const Eigen::Vector3d& v) { return glm::vec3(float(v.x()), float(v.y()), float(v.z())); }

}  // namespace

ViewRect view_rect(float width, float height) {
  const double top = ImGui::GetFrameHeight();
  return {width, height, kInspectorWidth, top, width, std::max(top + 1.0, double(height - kTimelineHeight - kStatusHeight))};
}

void draw_panels(Session& s, UiState& ui, float width, float height) {
  ui.rects.clear();
  for (const std::string& path : ui.dropped) s.open(path);
  ui.dropped.clear();
  shortcuts(s, ui);
  menu_bar(s, ui);
  inspector(s, ui, height);
  timeline(s, ui, width, height);
  status_bar(s, ui, width, height);
  path_prompt(s, ui, ui.open_prompt, PathAction::Open);
  path_prompt(s, ui, ui.save_prompt, PathAction::Save);
  path_prompt(s, ui, ui.export_prompt, PathAction::Export);
  draw_quit_prompt(s, ui);
  messages(s);
  viewport(s, ui, width, height);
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

void scene_overlays(const Session& s, gpu::SceneView& view) {
  const Document& d = s.doc;
  view.show_mesh = d.display.mesh;
  view.show_bones = d.display.bones;
  view.wireframe = d.display.wireframe;
  view.weight_colours = d.display.weight_colours;
  view.materials = d.display.materials;
  view.selected_bone = d.selected_bone;
  view.skeleton = &s.shown;
  view.T = &s.T;
  view.lines.clear();
  view.markers.clear();
  double scale = 0;
  for (const Bone& b : s.shown) scale = std::max(scale, b.length);
  if (scale <= 0) scale = 1;
  for (std::size_t i = 0; i < d.state.targets.size(); ++i) {
    const IkTarget& t = d.state.targets[i];
    const bool dragged = static_cast<int>(i) == s.dragged_target;
    gpu::Marker marker;
    marker.position = to_glm(t.position);
    marker.radius = static_cast<float>(0.06 * scale);
    marker.colour = dragged ? glm::vec4(1, 0.9f, 0.2f, 1) : t.pinned ? glm::vec4(1, 0.3f, 0.3f, 1) : glm::vec4(0.3f, 0.9f, 1, 1);
    view.markers.push_back(marker);
    const Eigen::Vector3d tip = s.tip(t.bone);
    if ((tip - t.position).norm() > 1e-3 * scale)  // unreachable (or not yet reached): a thin line to the tip
      view.lines.push_back({to_glm(tip), to_glm(t.position), glm::vec4(1, 0.4f, 0.4f, 1)});
    // The dragged target as the gesture has it, the others as the document does.
    const IkTarget& shown_goal = dragged ? s.drag_goal : t;
    if (shown_goal.oriented) {  // rotation rings about the goal frame's x (red), y (green), z (blue)
      const glm::vec4 ring_colours[3] = {{1, 0.3f, 0.3f, 1}, {0.3f, 1, 0.3f, 1}, {0.35f, 0.5f, 1, 1}};
      for (int axis = 0; axis < 3; ++axis) {
        const std::vector<Eigen::Vector3d> ring = ring_points(shown_goal, axis, ring_radius(s.shown));
        for (int k = 0; k < kRingSegments; ++k)
          view.lines.push_back({to_glm(ring[k]), to_glm(ring[(k + 1) % kRingSegments]), ring_colours[axis]});
      }
    }
    if (shown_goal.has_pole) {  // a violet marker, and a thin line to the joint it turns
      gpu::Marker pole;
      pole.position = to_glm(shown_goal.pole);
      pole.radius = static_cast<float>(0.04 * scale);
      pole.colour = glm::vec4(0.8f, 0.4f, 1, 1);
      view.markers.push_back(pole);
      Eigen::Vector3d root, middle;
      s.chain_joints(shown_goal, root, middle);
      view.lines.push_back({to_glm(shown_goal.pole), to_glm(middle), pole.colour});
    }
  }
  // Limit arcs of the selected bone, in its parent's frame at the joint:
  // bend sweeps Rz over [min, max] at the current second twist, the second
  // twist sweeps Rx around the bent direction, the first twist sweeps a spoke
  // around the bone's own axis.
  const int b = d.selected_bone;
  if (b < 0 || b >= static_cast<int>(s.shown.size())) return;
  const Bone& bone = s.shown[b];
  const Eigen::Affine3d frame =
      (bone.parent >= 0 ? s.T[bone.parent] : Eigen::Affine3d::Identity()) * bone.motion * bone.rest_T;
  const Eigen::Vector3d joint = frame * Eigen::Vector3d::Zero();
  const double r = 0.6 * std::max(bone.length, 1e-6);
  const glm::vec4 colours[3] = {{1, 0.35f, 0.35f, 1}, {0.35f, 1, 0.35f, 1}, {0.4f, 0.55f, 1, 1}};
  for (int a = 0; a < 3; ++a) {
    const double lo = std::isfinite(bone.xzx_min[a]) ? bone.xzx_min[a] : -180.0;
    const double hi = std::isfinite(bone.xzx_max[a]) ? bone.xzx_max[a] : 180.0;
    auto point = [&](double value) -> Eigen::Vector3d {
      Eigen::Vector3d x = bone.xzx;
      x[a] = value;
      if (a == 0) {  // a spoke around the bone's axis at half its length
        const Eigen::Affine3d R = euler_angles_to_transform(x);
        return frame * (R * Eigen::Vector3d(0.5 * bone.length, 0.3 * r, 0));
      }
      return joint + frame.linear() * direction_of(x) * r;
    };
    const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / 5.0)));
    Eigen::Vector3d previous = point(lo);
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d next = point(lo + (hi - lo) * k / n);
      view.lines.push_back({to_glm(previous), to_glm(next), colours[a]});
      previous = next;
    }
    const Eigen::Vector3d centre = a == 0 ? frame * (euler_angles_to_transform(bone.xzx) * Eigen::Vector3d(0.5 * bone.length, 0, 0))
                                          : joint;
    view.lines.push_back({to_glm(centre), to_glm(point(bone.xzx[a])), glm::vec4(1, 1, 1, 1)});
  }
}

}  // namespace kinema::editor

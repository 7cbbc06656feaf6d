// The 3D view: camera gestures, picking, IK target drags, and the overlays drawn on the scene.
#include "editor/panels/panel_parts.h"

#include <algorithm>
#include <cmath>

#include "editor/viewport/camera.h"
#include "editor/viewport/picking.h"
#include "editor/viewport/target_gizmo.h"
#include "kinema/runtime/euler_angles_to_transform.h"

namespace kinema::editor {

// A click in skeleton editing: a handle of the selected bone within 10 pixels
// starts its drag; Shift+click adds a bone inside the mesh; any other click
// picks a bone.
void skeleton_click(Session& s, UiState& ui, const ViewRect& rect, const ImVec2& mouse) {
  const Camera& camera = s.doc.camera;
  const bool shift = ImGui::GetIO().KeyShift;
  Eigen::Vector3d handles[2];
  if (!shift && s.skeleton_handles(handles)) {
    double best = 10.0;
    int hit = -1;
    for (int h = 1; h >= 0; --h) {  // the tip first: a short bone's handles overlap
      Eigen::Vector2d px;
      if (project_to_pixel(camera, rect, handles[h], px) && (px - Eigen::Vector2d(mouse.x, mouse.y)).norm() < best) {
        best = (px - Eigen::Vector2d(mouse.x, mouse.y)).norm();
        hit = h;
      }
    }
    if (hit >= 0) {
      s.begin_handle_drag(hit);
      ui.handle_drag = true;
      ui.handle_anchor = handles[hit];
      ui.handle_offset = handles[hit] - drag_on_view_plane(camera, rect, mouse.x, mouse.y, handles[hit]);
      return;
    }
  }
  Eigen::Vector3d origin, direction;
  pixel_ray(camera, rect, mouse.x, mouse.y, origin, direction);
  if (shift) {
    Eigen::Vector3d inside;
    if (s.inside_point(origin, direction, inside)) s.add_bone_at(inside);
    return;
  }
  s.pending_joint.reset();
  s.doc.selected_bone = pick_bone(s.shown, s.T, origin, direction);
}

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
    Eigen::Vector3d at_rest;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !alt && s.editing_skeleton) {
      skeleton_click(s, ui, rect, mouse);
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !alt && s.painting && [&] {
          Eigen::Vector3d origin, direction;
          pixel_ray(camera, rect, mouse.x, mouse.y, origin, direction);
          return s.surface_point(origin, direction, at_rest);
        }()) {
      // Weight Paint: a click on the mesh starts a stroke (one off it picks a bone).
      ui.painting_stroke = s.begin_stroke(at_rest);
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !alt) {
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
  if (ui.handle_drag) {
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      s.end_handle_drag();
      ui.handle_drag = false;
    } else if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
      s.drag_handle_to(drag_on_view_plane(camera, rect, mouse.x, mouse.y, ui.handle_anchor) + ui.handle_offset);
    }
  }
  if (ui.painting_stroke) {
    Eigen::Vector3d origin, direction, at_rest;
    pixel_ray(camera, rect, mouse.x, mouse.y, origin, direction);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      s.end_stroke();
      ui.painting_stroke = false;
    } else if (s.surface_point(origin, direction, at_rest)) {
      s.stroke_to(at_rest);
    }
  }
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

// Motion paths: each tip's polyline over the clip, a small dot at every
// frame and a larger one at every key of the bone's own track.
void motion_path_overlays(const std::vector<MotionPath>& paths, double scale, gpu::SceneView& view) {
  const glm::vec4 line(0.95f, 0.85f, 0.55f, 1), dot(0.9f, 0.9f, 0.9f, 1), key(1, 0.55f, 0.15f, 1);
  for (const MotionPath& path : paths)
    for (std::size_t k = 0; k < path.points.size(); ++k) {
      if (k > 0) view.lines.push_back({to_glm(path.points[k - 1]), to_glm(path.points[k]), line});
      gpu::Marker marker;
      marker.position = to_glm(path.points[k]);
      marker.radius = static_cast<float>((path.keyed[k] ? 0.05 : 0.02) * scale);
      marker.colour = path.keyed[k] ? key : dot;
      view.markers.push_back(marker);
    }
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
  motion_path_overlays(s.motion_paths.paths(), scale, view);
  Eigen::Vector3d handles[2];
  if (s.skeleton_handles(handles))
    for (int h = 0; h < 2; ++h) {
      gpu::Marker marker;
      marker.position = to_glm(handles[h]);
      marker.radius = static_cast<float>(0.04 * scale);
      marker.colour = h == 0 ? glm::vec4(1, 1, 1, 1) : glm::vec4(1, 0.6f, 0.2f, 1);
      view.markers.push_back(marker);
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

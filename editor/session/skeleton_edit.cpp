// Skeleton editing in the session (session.h): handle drags, bones added by
// clicks inside the mesh, extrude, delete and symmetrise.
#include <algorithm>
#include <cmath>

#include "editor/session/session.h"
#include "kinema/document/commands.h"
#include "kinema/rigging/triangle_bvh.h"

namespace kinema::editor {

bool Session::inside_point(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector3d& point) {
  const Model& rig = *doc.rig;
  std::vector<double> hits;
  for (Eigen::Index f = 0; f < rig.F.rows(); ++f) {
    double t, u, v;
    if (line_meets_triangle(origin, direction, rig.V.row(rig.F(f, 0)).transpose(), rig.V.row(rig.F(f, 1)).transpose(),
                            rig.V.row(rig.F(f, 2)).transpose(), t, u, v) &&
        t > 0)
      hits.push_back(t);
  }
  std::sort(hits.begin(), hits.end());
  // Two triangles sharing the edge the ray crosses report one hit twice.
  hits.erase(std::unique(hits.begin(), hits.end(), [&](double a, double b) { return b - a <= 1e-9 * rig.skin.size; }),
             hits.end());
  if (hits.size() < 2) {
    report(hits.empty() ? "Click on the mesh to place a bone inside it."
                        : "The ray meets the mesh only once there: click where it passes through the mesh.");
    return false;
  }
  point = origin + 0.5 * (hits[0] + hits[1]) * direction;
  return true;
}

void Session::add_bone_at(const Eigen::Vector3d& point) {
  const int parent = doc.selected_bone;
  Eigen::Vector3d joint;
  if (parent >= 0 && parent < static_cast<int>(doc.state.skeleton.size())) {
    const Bone& p = doc.state.skeleton[parent];
    joint = p.rest_T * Eigen::Vector3d(p.length, 0, 0);
  } else if (pending_joint) {
    joint = *pending_joint;
  } else {
    pending_joint = point;
    return;
  }
  pending_joint.reset();
  if (execute(add_bone(parent, joint, point, unused_bone_name(doc.state.skeleton, "bone"))))
    doc.selected_bone = static_cast<int>(doc.state.skeleton.size()) - 1;
}

void Session::extrude_selected() {
  const int b = doc.selected_bone;
  if (b < 0 || b >= static_cast<int>(doc.state.skeleton.size())) {
    report("Select a bone to extrude from its tip.");
    return;
  }
  const Bone& bone = doc.state.skeleton[b];
  const Eigen::Vector3d tip = bone.rest_T * Eigen::Vector3d(bone.length, 0, 0);
  const Eigen::Vector3d end = bone.rest_T * Eigen::Vector3d(1.5 * bone.length, 0, 0);
  if (execute(add_bone(b, tip, end, unused_bone_name(doc.state.skeleton, bone.name))))
    doc.selected_bone = static_cast<int>(doc.state.skeleton.size()) - 1;
}

void Session::delete_selected_bone() {
  const int b = doc.selected_bone;
  if (b < 0) return;
  const int parent = doc.state.skeleton[b].parent;
  if (!execute(delete_bone(b, doc.rig))) return;
  // Bone indices after it shifted down: selections by index start again.
  doc.selected_bone = parent > b ? parent - 1 : parent;
  doc.selected_keys.clear();
  doc.selected_curve_keys.clear();
}

void Session::symmetrise_selected() {
  const int b = doc.selected_bone;
  if (b < 0 || b >= static_cast<int>(doc.state.skeleton.size())) {
    report("Select the bone to symmetrise from (it and the bones under it).");
    return;
  }
  const Skeleton& k = doc.state.skeleton;
  std::vector<int> chain;
  for (std::size_t c = 0; c < k.size(); ++c) {
    int up = static_cast<int>(c);
    while (up >= 0 && up != b) up = k[up].parent;
    if (up == b) chain.push_back(static_cast<int>(c));
  }
  execute(symmetrise_bones(chain));
}

bool Session::skeleton_handles(Eigen::Vector3d handles[2]) const {
  const int b = doc.selected_bone;
  if (!editing_skeleton || b < 0 || b >= static_cast<int>(doc.state.skeleton.size())) return false;
  const Bone& bone = doc.state.skeleton[b];
  handles[0] = bone.rest_T.translation();
  handles[1] = bone.rest_T * Eigen::Vector3d(bone.length, 0, 0);
  return true;
}

void Session::begin_handle_drag(int handle) {
  history.end_gesture();
  dragged_handle = handle;
}

void Session::drag_handle_to(const Eigen::Vector3d& position) {
  const int b = doc.selected_bone;
  if (dragged_handle < 0 || b < 0) return;
  if (!execute(dragged_handle == 0 ? move_joint(b, position, "skeleton handle drag")
                                   : move_tip(b, position, "skeleton handle drag")))
    dragged_handle = -1;
}

void Session::end_handle_drag() {
  history.end_gesture();
  dragged_handle = -1;
}

}  // namespace kinema::editor

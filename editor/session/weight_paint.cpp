// Weight painting in the session (session.h): strokes from the viewport's
// drags, the skin they give, and picking the mesh as shown.
#include <algorithm>
#include <cmath>
#include <limits>

#include "editor/session/session.h"
#include "kinema/rigging/triangle_bvh.h"
#include "kinema/runtime/skin_job.h"

namespace kinema::editor {

const CompactSkin& Session::skin() {
  if (!doc.state.weights) return doc.rig->skin;
  if (skin_weights_ != doc.state.weights) {
    // Painted weights name the document's bones, the rig's that remain and the ones added.
    painted_skin_ = doc.state.weights->compact_skin(doc.state.skeleton);
    painted_bones_ = doc.state.skeleton.size();
    skin_weights_ = doc.state.weights;
  }
  return painted_skin_;
}

std::size_t Session::skin_bones() {
  skin();
  return doc.state.weights ? painted_bones_ : doc.rig->skeleton.size();
}

void pose_for_skin(const Transforms& T, std::size_t bones, Transforms& out) {
  out.assign(T.begin(), T.begin() + std::min(T.size(), bones));
  out.resize(bones, Eigen::Affine3d::Identity());
}

bool Session::surface_point(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector3d& rest_point) {
  const Model& rig = *doc.rig;
  if (rig.F.rows() == 0 || skin().vertex_count() != static_cast<std::size_t>(rig.V.rows())) return false;
  Eigen::MatrixXd U, unused;
  Transforms pose;
  pose_for_skin(T, skin_bones(), pose);
  skin_reference(SkinningMethod::Lbs, skin(), rig.V, Eigen::MatrixXd(0, 3), pose, U, unused);
  double nearest = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < rig.F.rows(); ++f) {
    double t, u, v;
    if (!line_meets_triangle(origin, direction, U.row(rig.F(f, 0)).transpose(), U.row(rig.F(f, 1)).transpose(),
                             U.row(rig.F(f, 2)).transpose(), t, u, v) ||
        t <= 0 || t >= nearest)
      continue;
    nearest = t;
    rest_point = (1 - u - v) * rig.V.row(rig.F(f, 0)).transpose() + u * rig.V.row(rig.F(f, 1)).transpose() +
                 v * rig.V.row(rig.F(f, 2)).transpose();
  }
  return std::isfinite(nearest);
}

bool Session::begin_stroke(const Eigen::Vector3d& rest_point) {
  const int bone = doc.selected_bone;
  if (bone < 0 || bone >= static_cast<int>(doc.state.skeleton.size())) {
    report("Select a bone to paint its weights.");
    return false;
  }
  if (!paint_surface_ || paint_surface_->rig != doc.rig) paint_surface_ = paint_surface(doc.rig);
  stroke = WeightStroke{};
  stroke.bone = bone;
  stroke.locked = brush.locked;
  stroke.mode = brush.mode;
  stroke.falloff = brush.falloff;
  stroke.radius = brush.radius * doc.rig->skin.size;
  stroke.strength = brush.strength;
  stroke.value = brush.value;
  stroke.mirror = brush.mirror;
  stroke.dabs = {rest_point};
  history.end_gesture();
  if (execute(paint_weights(paint_surface_, stroke, "paint stroke"))) return true;
  stroke.dabs.clear();
  return false;
}

void Session::stroke_to(const Eigen::Vector3d& rest_point) {
  if (stroke.dabs.empty()) return;
  const double spacing = 0.25 * stroke.radius;
  const Eigen::Vector3d last = stroke.dabs.back();
  const double distance = (rest_point - last).norm();
  if (distance < spacing) return;
  const int steps = static_cast<int>(std::ceil(distance / spacing));
  for (int k = 1; k <= steps; ++k) stroke.dabs.push_back(last + (rest_point - last) * (double(k) / steps));
  if (!execute(paint_weights(paint_surface_, stroke, "paint stroke"))) stroke.dabs.clear();
}

void Session::end_stroke() {
  history.end_gesture();
  if (!stroke.dabs.empty()) last_stroke = stroke;
  stroke.dabs.clear();
}

}  // namespace kinema::editor

#pragma once
// What the 3D view draws at an IK target beyond its marker, and what dragging
// it means: three rotation rings around an oriented target (circles about the
// x, y and z axes of its goal frame) and a pole marker. Geometry in pose
// space; picking and drags in window pixels.
#include <Eigen/Core>
#include <vector>

#include "editor/viewport/camera.h"
#include "kinema/runtime/bone.h"
#include "kinema/runtime/ik_target.h"

namespace kinema::editor {

constexpr int kRingSegments = 48;

// Radius of the rings: 0.3 × the longest bone, the scale of the view's markers.
double ring_radius(const Skeleton& shown);

// The rotation of a w, x, y, z quaternion.
Eigen::Matrix3d rotation_of(const Eigen::Vector4d& wxyz);

// kRingSegments points of ring `axis` (0, 1, 2: the goal frame's x, y, z) of
// target t, radius `radius`, centred on its position.
std::vector<Eigen::Vector3d> ring_points(const IkTarget& t, int axis, double radius);

// The ring of t within 6 pixels of (px, py), nearest first, or -1.
int ring_under_pixel(const Camera& camera, const ViewRect& rect, const IkTarget& t, double radius, double px,
                     double py);

// A point of ring `axis` to grab: the one farthest on screen from the other
// two rings and at least 14 pixels from the target (false when the rings are
// behind the camera or the ring is too small to grab).
bool ring_grab_pixel(const Camera& camera, const ViewRect& rect, const IkTarget& t, int axis, double radius,
                     Eigen::Vector2d& pixel);

// The goal orientation after the mouse, holding ring `axis` of `start` (the
// target when the drag began), went from pixel `from` to `to`: a turn about
// the ring's axis by the angle the mouse swept around the target on screen,
// in the sense the ring is seen to turn.
Eigen::Vector4d turn_by_ring(const Camera& camera, const ViewRect& rect, const IkTarget& start, int axis,
                             const Eigen::Vector2d& from, const Eigen::Vector2d& to);

}  // namespace kinema::editor

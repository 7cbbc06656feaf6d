#include "editor/viewport/target_gizmo.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace kinema::editor {

namespace {

// Distance from p to the segment a–b, in pixels.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

double ring_radius(const Skeleton& shown) {
  double longest = 0;
  for (const Bone& b : shown) longest = std::max(longest, b.length);
  return 0.3 * (longest > 0 ? longest : 1.0);
}

Eigen::Matrix3d rotation_of(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized().toRotationMatrix();
}

std::vector<Eigen::Vector3d> ring_points(const IkTarget& t, const int axis, const double radius) {
  const Eigen::Matrix3d R = rotation_of(t.orientation);
  const Eigen::Vector3d u = R.col((axis + 1) % 3), v = R.col((axis + 2) % 3);
  std::vector<Eigen::Vector3d> points(kRingSegments);
  for (int i = 0; i < kRingSegments; ++i) {
    const double a = 2 * M_PI * i / kRingSegments;
    points[i] = t.position + radius * (std::cos(a) * u + std::sin(a) * v);
  }
  return points;
}

int ring_under_pixel(const Camera& camera, const ViewRect& rect, const IkTarget& t, const double radius,
                     const double px, const double py) {
  int hit = -1;
  double best = 6.0;
  const Eigen::Vector2d mouse(px, py);
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<Eigen::Vector3d> points = ring_points(t, axis, radius);
    for (int i = 0; i < kRingSegments; ++i) {
      Eigen::Vector2d a, b;
      if (!project_to_pixel(camera, rect, points[i], a) ||
          !project_to_pixel(camera, rect, points[(i + 1) % kRingSegments], b))
        continue;
      const double d = segment_distance(mouse, a, b);
      if (d < best) {
        best = d;
        hit = axis;
      }
    }
  }
  return hit;
}

bool ring_grab_pixel(const Camera& camera, const ViewRect& rect, const IkTarget& t, const int axis,
                     const double radius, Eigen::Vector2d& pixel) {
  Eigen::Vector2d centre;
  if (!project_to_pixel(camera, rect, t.position, centre)) return false;
  // Project the three rings; the grab point is the point of this ring farthest
  // on screen from the other two (they cross it twice each), clear of the
  // target's own marker.
  std::vector<Eigen::Vector2d> rings[3];
  for (int a = 0; a < 3; ++a)
    for (const Eigen::Vector3d& p : ring_points(t, a, radius)) {
      Eigen::Vector2d px;
      if (!project_to_pixel(camera, rect, p, px)) return false;
      rings[a].push_back(px);
    }
  double best = -1;
  for (const Eigen::Vector2d& candidate : rings[axis]) {
    if ((candidate - centre).norm() < 14.0) continue;
    double clearance = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      if (a != axis)
        for (int i = 0; i < kRingSegments; ++i)
          clearance = std::min(clearance, segment_distance(candidate, rings[a][i], rings[a][(i + 1) % kRingSegments]));
    if (clearance > best) {
      best = clearance;
      pixel = candidate;
    }
  }
  return best >= 0;
}

Eigen::Vector4d turn_by_ring(const Camera& camera, const ViewRect& rect, const IkTarget& start, const int axis,
                             const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  Eigen::Vector2d centre;
  if (!project_to_pixel(camera, rect, start.position, centre)) return start.orientation;
  const Eigen::Vector2d a = from - centre, b = to - centre;
  // Window pixels run y-down: a positive swept angle is clockwise as seen.
  const double swept = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  const Eigen::Matrix3d R = rotation_of(start.orientation);
  const Eigen::Vector3d world_axis = R.col(axis);
  Eigen::Vector3d eye, view;
  pixel_ray(camera, rect, centre.x(), centre.y(), eye, view);
  // A turn by +θ about an axis that points at the viewer looks anticlockwise.
  const double angle = world_axis.dot(view) < 0 ? -swept : swept;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, world_axis) * R);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

}  // namespace kinema::editor

#include "editor/viewport/camera.h"

#include <algorithm>
#include <cmath>

namespace kinema::editor {

namespace {

constexpr double kDegrees = M_PI / 180.0;

// Camera basis: forward (eye -> target), right, up.
void basis(const Camera& camera, Eigen::Vector3d& forward, Eigen::Vector3d& right, Eigen::Vector3d& up) {
  const double yaw = camera.yaw * kDegrees, pitch = camera.pitch * kDegrees;
  const Eigen::Vector3d back(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  forward = -back;
  right = forward.cross(Eigen::Vector3d::UnitY()).normalized();
  up = right.cross(forward);
}

}  // namespace

Eigen::Vector3d camera_eye(const Camera& camera) {
  Eigen::Vector3d forward, right, up;
  basis(camera, forward, right, up);
  return camera.target - camera.distance * forward;
}

Eigen::Matrix4d view_matrix(const Camera& camera) {
  Eigen::Vector3d forward, right, up;
  basis(camera, forward, right, up);
  const Eigen::Vector3d eye = camera_eye(camera);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -right.dot(eye);
  view(1, 3) = -up.dot(eye);
  view(2, 3) = forward.dot(eye);
  return view;
}

Eigen::Matrix4d projection_matrix(const Camera& camera, const ViewRect& rect) {
  const double width = std::max(rect.x1 - rect.x0, 1.0), height = std::max(rect.y1 - rect.y0, 1.0);
  const double aspect = width / height;
  const double f = 1.0 / std::tan(0.5 * camera.fov * kDegrees);
  const double n = camera.distance * 1e-3, far = camera.distance * 1e3;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = -f;  // Vulkan's y points down
  p(2, 2) = far / (n - far);
  p(2, 3) = far * n / (n - far);
  p(3, 2) = -1.0;
  // Map the region's [-1, 1]² onto its place in the window's clip space:
  // x' = sx·x + tx·w (row 3 of p gives w).
  const double W = std::max(rect.window_width, 1.0), H = std::max(rect.window_height, 1.0);
  const double sx = width / W, tx = (rect.x0 + rect.x1) / W - 1.0;
  const double sy = height / H, ty = (rect.y0 + rect.y1) / H - 1.0;
  Eigen::Matrix4d out = p;
  out.row(0) = sx * p.row(0) + tx * p.row(3);
  out.row(1) = sy * p.row(1) + ty * p.row(3);
  return out;
}

void pixel_ray(const Camera& camera, const ViewRect& rect, double px, double py, Eigen::Vector3d& origin,
               Eigen::Vector3d& direction) {
  Eigen::Vector3d forward, right, up;
  basis(camera, forward, right, up);
  const double width = std::max(rect.x1 - rect.x0, 1.0), height = std::max(rect.y1 - rect.y0, 1.0);
  const double t = std::tan(0.5 * camera.fov * kDegrees);
  const double aspect = width / height;
  const double x = (2.0 * (px - rect.x0) / width - 1.0) * t * aspect;
  const double y = (1.0 - 2.0 * (py - rect.y0) / height) * t;
  origin = camera_eye(camera);
  direction = (forward + x * right + y * up).normalized();
}

bool project_to_pixel(const Camera& camera, const ViewRect& rect, const Eigen::Vector3d& p, Eigen::Vector2d& pixel) {
  const Eigen::Vector4d clip = projection_matrix(camera, rect) * view_matrix(camera) * p.homogeneous();
  if (clip.w() <= 0) return false;
  pixel = Eigen::Vector2d((clip.x() / clip.w() + 1.0) * 0.5 * rect.window_width,
                          (clip.y() / clip.w() + 1.0) * 0.5 * rect.window_height);
  return true;
}

void orbit(Camera& camera, double dx, double dy) {
  camera.yaw = std::fmod(camera.yaw - 0.4 * dx, 360.0);
  camera.pitch = std::clamp(camera.pitch + 0.4 * dy, -89.0, 89.0);
}

void pan(Camera& camera, double dx, double dy, double height) {
  Eigen::Vector3d forward, right, up;
  basis(camera, forward, right, up);
  const double per_pixel = 2.0 * camera.distance * std::tan(0.5 * camera.fov * kDegrees) / std::max(height, 1.0);
  camera.target += per_pixel * (-dx * right + dy * up);
}

void zoom(Camera& camera, double steps) { camera.distance = std::max(1e-6, camera.distance * std::pow(0.9, steps)); }

Eigen::Vector3d drag_on_view_plane(const Camera& camera, const ViewRect& rect, double px, double py,
                                   const Eigen::Vector3d& anchor) {
  Eigen::Vector3d origin, direction, forward, right, up;
  pixel_ray(camera, rect, px, py, origin, direction);
  basis(camera, forward, right, up);
  const double along = direction.dot(forward);
  if (std::abs(along) < 1e-12) return anchor;
  return origin + direction * ((anchor - origin).dot(forward) / along);
}

}  // namespace kinema::editor

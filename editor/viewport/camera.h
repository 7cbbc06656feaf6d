#pragma once
// Orbit camera maths for the viewport: view and projection matrices, rays
// through pixels, orbit / pan / zoom gestures, framing a box.
//
// Conventions: right-handed world, +y up; Vulkan clip space (x right, y down,
// depth 0 near .. 1 far). Pixels have (0, 0) at the top-left of the viewport.
#include <Eigen/Geometry>

#include "kinema/document/document.h"

namespace kinema::editor {

// Where the 3D view shows: the window's size and the region of it that the
// panels leave visible (pixels). The projection centres the view in the region.
struct ViewRect {
  double window_width = 1, window_height = 1;
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  static ViewRect whole(double width, double height) { return {width, height, 0, 0, width, height}; }
};

// Camera position in world space.
Eigen::Vector3d camera_eye(const Camera& camera);

// World -> view (camera looks down -z).
Eigen::Matrix4d view_matrix(const Camera& camera);

// View -> Vulkan clip space of the whole window, the view centred in the region.
Eigen::Matrix4d projection_matrix(const Camera& camera, const ViewRect& rect);

// The ray through window pixel (px, py): origin at the eye, unit direction.
void pixel_ray(const Camera& camera, const ViewRect& rect, double px, double py, Eigen::Vector3d& origin,
               Eigen::Vector3d& direction);

// Window pixel of a world point (false when it is behind the camera).
bool project_to_pixel(const Camera& camera, const ViewRect& rect, const Eigen::Vector3d& p, Eigen::Vector2d& pixel);

// Gestures, in pixels of mouse motion.
void orbit(Camera& camera, double dx, double dy);
void pan(Camera& camera, double dx, double dy, double height);
void zoom(Camera& camera, double steps);  // positive steps move closer

// The point where the pixel's ray meets the plane through `anchor` facing the
// camera: how a dragged IK target follows the mouse at its own depth.
Eigen::Vector3d drag_on_view_plane(const Camera& camera, const ViewRect& rect, double px, double py,
                                   const Eigen::Vector3d& anchor);

}  // namespace kinema::editor

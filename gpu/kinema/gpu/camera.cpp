#include "kinema/gpu/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace kinema::gpu {

Camera frame_bounding_box(const glm::vec3& box_min, const glm::vec3& box_max, const Orbit& orbit,
                          float aspect) {
  Camera camera;
  camera.target = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-6f);
  const float half_fov = glm::radians(orbit.fov_degrees) * 0.5f;
  // The narrower of the two view angles decides how far the sphere must be.
  const float half_narrow = aspect < 1.0f ? std::atan(std::tan(half_fov) * aspect) : half_fov;
  const float distance = orbit.distance > 0.0f ? orbit.distance : radius / std::sin(half_narrow);
  const float yaw = glm::radians(orbit.yaw_degrees), pitch = glm::radians(orbit.pitch_degrees);
  const glm::vec3 direction(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  camera.eye = camera.target + distance * direction;
  // Straight above or below, +y cannot be the up vector.
  const glm::vec3 up = std::abs(std::cos(pitch)) < 1e-4f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  camera.view = glm::lookAtRH(camera.eye, camera.target, up);
  const float near_plane = std::max(distance - radius * 1.5f, distance * 1e-3f);
  const float far_plane = distance + radius * 4.0f;
  camera.projection = glm::perspectiveRH_ZO(2.0f * half_fov, aspect, near_plane, far_plane);
  camera.projection[1][1] *= -1.0f;  // Vulkan's clip y points down
  return camera;
}

}  // namespace kinema::gpu

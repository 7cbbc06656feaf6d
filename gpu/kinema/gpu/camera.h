#pragma once
// An orbit camera for the scene renderer, in Vulkan clip conventions
// (right-handed world, +y up, clip y pointing down, depth in [0, 1]).
//
// Inputs:
//   box_min, box_max  the model's axis-aligned bounding box, world space
//   orbit             yaw about +y and pitch above the horizon in degrees,
//                     distance from the box centre (≤ 0: frame the whole box)
//   aspect            width / height of the target
// Outputs:
//   returns           view and projection matrices and the eye position
#include <glm/glm.hpp>

namespace kinema::gpu {

struct Orbit {
  float yaw_degrees = 30.0f;
  float pitch_degrees = 20.0f;
  float distance = 0.0f;  // ≤ 0: far enough that the box's bounding sphere fits the view
  float fov_degrees = 40.0f;  // vertical
};

struct Camera {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 eye{0.0f};
  glm::vec3 target{0.0f};
  glm::mat4 view_projection() const { return projection * view; }
};

Camera frame_bounding_box(const glm::vec3& box_min, const glm::vec3& box_max, const Orbit& orbit,
                          float aspect);

}  // namespace kinema::gpu

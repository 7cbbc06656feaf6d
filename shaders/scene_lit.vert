#version 450
// Lit triangles of the scene: the skinned mesh, bones, markers.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 colour;
layout(push_constant) uniform Push {
  mat4 view_projection;
  vec4 light_direction;  // world space, towards the light
} push;
layout(location = 0) out vec3 world_normal;
layout(location = 1) out vec4 vertex_colour;
void main() {
  gl_Position = push.view_projection * vec4(position, 1.0);
  world_normal = normal;
  vertex_colour = colour;
}

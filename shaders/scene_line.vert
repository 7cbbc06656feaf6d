#version 450
// Unlit lines of the scene: grid, overlays, wireframe edges.
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 colour;
layout(push_constant) uniform Push {
  mat4 view_projection;
  vec4 light_direction;
} push;
layout(location = 0) out vec4 vertex_colour;
void main() {
  gl_Position = push.view_projection * vec4(position, 1.0);
  vertex_colour = colour;
}

#version 450
// The skinned mesh in its own colours: base colour factor per vertex, the
// base colour texture through TEXCOORD_0.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 colour;  // linear base colour factor
layout(location = 3) in vec2 uv;
layout(push_constant) uniform Push {
  mat4 view_projection;
  vec4 light_direction;  // world space, towards the light
} push;
layout(location = 0) out vec3 world_normal;
layout(location = 1) out vec4 base_factor;
layout(location = 2) out vec2 texture_uv;
void main() {
  gl_Position = push.view_projection * vec4(position, 1.0);
  world_normal = normal;
  base_factor = colour;
  texture_uv = uv;
}

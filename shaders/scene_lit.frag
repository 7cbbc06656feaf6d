#version 450
layout(location = 0) in vec3 world_normal;
layout(location = 1) in vec4 vertex_colour;
layout(push_constant) uniform Push {
  mat4 view_projection;
  vec4 light_direction;
} push;
layout(location = 0) out vec4 out_colour;
void main() {
  // Two-sided diffuse plus ambient: open meshes and flipped faces stay visible.
  vec3 n = normalize(world_normal);
  float diffuse = abs(dot(n, normalize(push.light_direction.xyz)));
  out_colour = vec4(vertex_colour.rgb * (0.3 + 0.7 * diffuse), vertex_colour.a);
}

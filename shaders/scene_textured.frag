#version 450
layout(location = 0) in vec3 world_normal;
layout(location = 1) in vec4 base_factor;
layout(location = 2) in vec2 texture_uv;
layout(push_constant) uniform Push {
  mat4 view_projection;
  vec4 light_direction;
} push;
// An sRGB image: sampling returns linear colour.
layout(set = 0, binding = 0) uniform sampler2D base_colour_texture;
layout(location = 0) out vec4 out_colour;

// Colour attachments are UNORM images shown as sRGB, so linear light is encoded here.
vec3 linear_to_srgb(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  vec3 base = base_factor.rgb * texture(base_colour_texture, texture_uv).rgb;
  // The same two-sided diffuse plus ambient as scene_lit, in linear light; surfaces are opaque.
  vec3 n = normalize(world_normal);
  float diffuse = abs(dot(n, normalize(push.light_direction.xyz)));
  out_colour = vec4(linear_to_srgb(base * (0.3 + 0.7 * diffuse)), 1.0);
}

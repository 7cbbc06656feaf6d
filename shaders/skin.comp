#version 450
// Morphing and skinning of one vertex per invocation, LBS or DQS (kinema/gpu/gpu_skinner.h).
// Influences: `influences` slots per vertex; bone indices are uint16 packed two
// per uint32 (slot p in word p/2, low half first); the palette has #bones + 1
// entries, the last the identity for unweighted vertices.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer RestPositions { float rest_positions[]; };
layout(std430, set = 0, binding = 1) readonly buffer RestNormals { float rest_normals[]; };
layout(std430, set = 0, binding = 2) readonly buffer Bones { uint bone_pairs[]; };
layout(std430, set = 0, binding = 3) readonly buffer Weights { float weights[]; };
// Three rows of each bone's 4x4 matrix.
layout(std430, set = 0, binding = 4) readonly buffer Palette { vec4 palette[]; };
// Unit dual quaternion of each bone: real (x, y, z, w), then dual.
layout(std430, set = 0, binding = 5) readonly buffer DualQuaternions { vec4 dual_quaternions[]; };
layout(std430, set = 0, binding = 6) writeonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 7) writeonly buffer Normals { float normals[]; };
// Morph targets: vertex j's entries are [morph_offsets[j], morph_offsets[j + 1]),
// each a target's deltas for it; a weight per target (kinema/gpu/gpu_skinner.h).
layout(std430, set = 0, binding = 8) readonly buffer MorphOffsets { uint morph_offsets[]; };
struct MorphDelta {
  vec3 position;
  uint target;
  vec3 normal;
  float unused;
};
layout(std430, set = 0, binding = 9) readonly buffer MorphDeltas { MorphDelta morph_deltas[]; };
layout(std430, set = 0, binding = 10) readonly buffer MorphWeights { float morph_weights[]; };

layout(push_constant) uniform Push {
  uint vertex_count;
  uint influences;
  uint method;  // 0 LBS, 1 DQS
  uint morphed;  // 1 when the mesh has morph targets
} push;

uint bone_of(uint slot) {
  uint word = bone_pairs[slot >> 1];
  return (slot & 1u) == 0u ? (word & 0xffffu) : (word >> 16);
}

vec3 rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

void main() {
  uint j = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u + gl_LocalInvocationID.x;
  if (j >= push.vertex_count) return;
  vec3 v = vec3(rest_positions[3 * j], rest_positions[3 * j + 1], rest_positions[3 * j + 2]);
  vec3 n = vec3(rest_normals[3 * j], rest_normals[3 * j + 1], rest_normals[3 * j + 2]);
  // Morph, then skin (glTF 2.0 §3.7.2.2). The normal need not be unit here:
  // both methods normalise what they output.
  if (push.morphed != 0u) {
    for (uint e = morph_offsets[j]; e < morph_offsets[j + 1u]; ++e) {
      float w = morph_weights[morph_deltas[e].target];
      v += w * morph_deltas[e].position;
      n += w * morph_deltas[e].normal;
    }
  }
  uint first = j * push.influences;
  vec3 p;
  vec3 m;
  if (push.method == 0u) {
    vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
    for (uint k = 0u; k < push.influences; ++k) {
      float w = weights[first + k];
      uint b = bone_of(first + k);
      r0 += w * palette[3 * b];
      r1 += w * palette[3 * b + 1];
      r2 += w * palette[3 * b + 2];
    }
    p = vec3(dot(r0, vec4(v, 1.0)), dot(r1, vec4(v, 1.0)), dot(r2, vec4(v, 1.0)));
    // Cofactor of the blended 3x3 part A is det(A)·A^-T: the inverse transpose
    // up to scale, without a division. A blend that folds space (det < 0) must
    // not flip the normal, hence the sign.
    vec3 a0 = vec3(r0.x, r1.x, r2.x), a1 = vec3(r0.y, r1.y, r2.y), a2 = vec3(r0.z, r1.z, r2.z);
    vec3 c0 = cross(a1, a2);
    float orientation = dot(a0, c0) < 0.0 ? -1.0 : 1.0;
    m = orientation * (mat3(c0, cross(a2, a0), cross(a0, a1)) * n);
  } else {
    uint pivot = bone_of(first);
    vec4 q0 = dual_quaternions[2 * pivot];
    vec4 real = vec4(0.0), dual = vec4(0.0);
    for (uint k = 0u; k < push.influences; ++k) {
      float w = weights[first + k];
      uint b = bone_of(first + k);
      vec4 q = dual_quaternions[2 * b];
      // Antipodality: blend every rotation in the pivot's hemisphere.
      float s = dot(q0, q) < 0.0 ? -w : w;
      real += s * q;
      dual += s * dual_quaternions[2 * b + 1];
    }
    float len = length(real);
    real /= len;
    dual /= len;
    vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
    p = rotate(real, v) + t;
    m = rotate(real, n);
  }
  positions[3 * j] = p.x;
  positions[3 * j + 1] = p.y;
  positions[3 * j + 2] = p.z;
  m = normalize(m);
  normals[3 * j] = m.x;
  normals[3 * j + 1] = m.y;
  normals[3 * j + 2] = m.z;
}

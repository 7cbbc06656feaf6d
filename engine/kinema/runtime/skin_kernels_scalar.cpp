// The portable path: one vertex at a time, plain float code. It is also the
// tail loop of the SIMD paths, so every path gives the same result per vertex
// up to rounding.
#include <cmath>

#include "kinema/runtime/skin_kernels.h"

namespace kinema {

namespace {

void normalise(float n[3]) {
  const float length2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  const float scale = length2 > 1e-30f ? 1.0f / std::sqrt(length2) : 0.0f;
  for (int c = 0; c < 3; ++c) n[c] *= scale;
}

void cross(const float a[3], const float b[3], float out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

void skin_lbs_scalar(const SkinKernelArgs& a) {
  const int influences = a.influences;
  for (std::size_t j = a.begin; j < a.end; ++j) {
    float m[12] = {};
    for (int k = 0; k < influences; ++k) {
      const float w = a.weights[j * influences + k];
      const float* bone = a.bone_data + kLbsBoneFloats * a.bones[j * influences + k];
      for (int e = 0; e < 12; ++e) m[e] += w * bone[e];
    }
    const float* p = a.rest_positions + 3 * j;
    for (int r = 0; r < 3; ++r)
      a.positions[3 * j + r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
    if (!a.rest_normals) continue;
    // The cofactor matrix is det·M⁻ᵀ: exact for any invertible blend, no division.
    const float c0[3] = {m[0], m[4], m[8]}, c1[3] = {m[1], m[5], m[9]}, c2[3] = {m[2], m[6], m[10]};
    float k0[3], k1[3], k2[3];
    cross(c1, c2, k0);
    cross(c2, c0, k1);
    cross(c0, c1, k2);
    const float* n = a.rest_normals + 3 * j;
    const float det = c0[0] * k0[0] + c0[1] * k0[1] + c0[2] * k0[2];
    const float sign = std::copysign(1.0f, det);  // a mirrored blend keeps the normal's side
    float out[3];
    for (int c = 0; c < 3; ++c) out[c] = sign * (k0[c] * n[0] + k1[c] * n[1] + k2[c] * n[2]);
    normalise(out);
    for (int c = 0; c < 3; ++c) a.normals[3 * j + c] = out[c];
  }
}

void skin_dqs_scalar(const SkinKernelArgs& a) {
  const int influences = a.influences;
  for (std::size_t j = a.begin; j < a.end; ++j) {
    float q[8] = {};
    const float* first = a.bone_data + kDqsBoneFloats * a.bones[j * influences];
    for (int k = 0; k < influences; ++k) {
      const float* bone = a.bone_data + kDqsBoneFloats * a.bones[j * influences + k];
      // Antipodality: q and -q are the same rotation; blend on the first's side.
      // copysign has no branch to mispredict, and flips on the sign bit as the
      // SIMD paths do.
      const float dot = bone[0] * first[0] + bone[1] * first[1] + bone[2] * first[2] + bone[3] * first[3];
      const float w = std::copysign(1.0f, dot) * a.weights[j * influences + k];
      for (int e = 0; e < 8; ++e) q[e] += w * bone[e];
    }
    const float norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    const float inv = norm2 > 1e-30f ? 1.0f / std::sqrt(norm2) : 0.0f;
    for (float& e : q) e *= inv;
    const float u[3] = {q[0], q[1], q[2]}, w = q[3], d[3] = {q[4], q[5], q[6]}, dw = q[7];
    // Rotation: v' = v + 2u × (u × v + w·v); translation: 2·vec(dual·real*).
    float ud[3];
    cross(u, d, ud);
    const float* p = a.rest_positions + 3 * j;
    float uv[3], t[3], rt[3];
    cross(u, p, uv);
    for (int c = 0; c < 3; ++c) t[c] = uv[c] + w * p[c];
    cross(u, t, rt);
    for (int c = 0; c < 3; ++c)
      a.positions[3 * j + c] = p[c] + 2.0f * rt[c] + 2.0f * (w * d[c] - dw * u[c] + ud[c]);
    if (!a.rest_normals) continue;
    const float* n = a.rest_normals + 3 * j;
    float out[3];
    cross(u, n, uv);
    for (int c = 0; c < 3; ++c) t[c] = uv[c] + w * n[c];
    cross(u, t, rt);
    for (int c = 0; c < 3; ++c) out[c] = n[c] + 2.0f * rt[c];
    normalise(out);
    for (int c = 0; c < 3; ++c) a.normals[3 * j + c] = out[c];
  }
}

}  // namespace kinema

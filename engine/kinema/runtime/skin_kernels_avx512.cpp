// AVX-512 (F, VL, DQ, BW) kernels, called only when the CPU has them. LBS
// works on 16 vertices per block in 512-bit registers; DQS is the 8-vertex
// body of skin_simd_kernels.h with 32 registers.
//
// LBS, per block: each vertex blends its bones' 16-float records (three rows
// of four, then padding) with one 512-bit FMA per influence, the weight
// broadcast from memory; a 16×16 transpose turns the 16 blends into one
// register per matrix entry; positions and normals are then transformed 16 at
// a time, read and written as three registers of interleaved xyz. Against the
// 8-vertex body this halves the shuffles per vertex of the transposes and the
// (de)interleaving, which were a third of the work (docs/benchmarks.md).
//
// Inputs and outputs: SkinKernelArgs (skin_kernels.h).
#include <immintrin.h>

#include "kinema/runtime/skin_kernels.h"

#pragma GCC push_options
// GCC 12 warns inside its own AVX-512 intrinsics, which start from
// _mm512_undefined_ps() on purpose (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC target("avx2,fma,avx512f,avx512vl,avx512dq,avx512bw")

namespace kinema {
namespace {
#include "kinema/runtime/skin_simd_kernels.h"

// 48 floats of interleaved xyz, 16 vertices, to one register per component.
// Component c of vertex i is float 3i + c: a two-source permute takes those
// in the first two registers (3i + c < 32), a second one the rest.
inline void deinterleave16(const float* xyz, __m512& x, __m512& y, __m512& z) {
  const __m512 v0 = _mm512_loadu_ps(xyz), v1 = _mm512_loadu_ps(xyz + 16), v2 = _mm512_loadu_ps(xyz + 32);
  const __m512i x01 = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0);
  const __m512i x2 = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29);
  const __m512i y01 = _mm512_setr_epi32(1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0);
  const __m512i y2 = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30);
  const __m512i z01 = _mm512_setr_epi32(2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0);
  const __m512i z2 = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31);
  x = _mm512_permutex2var_ps(_mm512_permutex2var_ps(v0, x01, v1), x2, v2);
  y = _mm512_permutex2var_ps(_mm512_permutex2var_ps(v0, y01, v1), y2, v2);
  z = _mm512_permutex2var_ps(_mm512_permutex2var_ps(v0, z01, v1), z2, v2);
}

// The inverse: output float l is component l % 3 of vertex l / 3, taken from
// x and y by one permute (indices < 32), z by the second.
inline void interleave16(__m512 x, __m512 y, __m512 z, float* xyz) {
  const __m512i a0 = _mm512_setr_epi32(0, 16, 0, 1, 17, 0, 2, 18, 0, 3, 19, 0, 4, 20, 0, 5);
  const __m512i b0 = _mm512_setr_epi32(0, 1, 16, 3, 4, 17, 6, 7, 18, 9, 10, 19, 12, 13, 20, 15);
  const __m512i a1 = _mm512_setr_epi32(21, 0, 6, 22, 0, 7, 23, 0, 8, 24, 0, 9, 25, 0, 10, 26);
  const __m512i b1 = _mm512_setr_epi32(0, 21, 2, 3, 22, 5, 6, 23, 8, 9, 24, 11, 12, 25, 14, 15);
  const __m512i a2 = _mm512_setr_epi32(0, 11, 27, 0, 12, 28, 0, 13, 29, 0, 14, 30, 0, 15, 31, 0);
  const __m512i b2 = _mm512_setr_epi32(26, 1, 2, 27, 4, 5, 28, 7, 8, 29, 10, 11, 30, 13, 14, 31);
  _mm512_storeu_ps(xyz, _mm512_permutex2var_ps(_mm512_permutex2var_ps(x, a0, y), b0, z));
  _mm512_storeu_ps(xyz + 16, _mm512_permutex2var_ps(_mm512_permutex2var_ps(x, a1, y), b1, z));
  _mm512_storeu_ps(xyz + 32, _mm512_permutex2var_ps(_mm512_permutex2var_ps(x, a2, y), b2, z));
}

// m[i] holds vertex i's 16 floats; afterwards m[e] lane i is vertex i's float
// e, for e < 12 (the padding's four are not needed). Two in-lane stages make
// 4×4 blocks, then 128-bit lanes move between registers.
inline void transpose16x12(__m512 m[16]) {
  __m512 t[16];
  for (int k = 0; k < 16; k += 2) {
    t[k] = _mm512_unpacklo_ps(m[k], m[k + 1]);
    t[k + 1] = _mm512_unpackhi_ps(m[k], m[k + 1]);
  }
  __m512 u[16];  // u[4g + c] lane L: vertices 4g..4g+3's float 4L + c
  for (int g = 0; g < 16; g += 4) {
    u[g] = _mm512_shuffle_ps(t[g], t[g + 2], _MM_SHUFFLE(1, 0, 1, 0));
    u[g + 1] = _mm512_shuffle_ps(t[g], t[g + 2], _MM_SHUFFLE(3, 2, 3, 2));
    u[g + 2] = _mm512_shuffle_ps(t[g + 1], t[g + 3], _MM_SHUFFLE(1, 0, 1, 0));
    u[g + 3] = _mm512_shuffle_ps(t[g + 1], t[g + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int c = 0; c < 4; ++c) {
    const __m512 p = _mm512_shuffle_f32x4(u[c], u[4 + c], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512 q = _mm512_shuffle_f32x4(u[c], u[4 + c], _MM_SHUFFLE(3, 1, 3, 1));
    const __m512 r = _mm512_shuffle_f32x4(u[8 + c], u[12 + c], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512 s = _mm512_shuffle_f32x4(u[8 + c], u[12 + c], _MM_SHUFFLE(3, 1, 3, 1));
    m[c] = _mm512_shuffle_f32x4(p, r, _MM_SHUFFLE(2, 0, 2, 0));
    m[4 + c] = _mm512_shuffle_f32x4(q, s, _MM_SHUFFLE(2, 0, 2, 0));
    m[8 + c] = _mm512_shuffle_f32x4(p, r, _MM_SHUFFLE(3, 1, 3, 1));
  }
}

// As normalise() of the 8-vertex body: rsqrt14 and one Newton step, 0 for a zero vector.
inline void normalise16(__m512& x, __m512& y, __m512& z) {
  const __m512 length2 = _mm512_fmadd_ps(x, x, _mm512_fmadd_ps(y, y, _mm512_mul_ps(z, z)));
  const __m512 estimate = _mm512_rsqrt14_ps(length2);
  const __m512 refined = _mm512_mul_ps(
      _mm512_mul_ps(_mm512_set1_ps(0.5f), estimate),
      _mm512_fnmadd_ps(_mm512_mul_ps(length2, estimate), estimate, _mm512_set1_ps(3.0f)));
  const __m512 scale =
      _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(length2, _mm512_set1_ps(1e-30f), _CMP_GT_OQ), refined);
  x = _mm512_mul_ps(x, scale);
  y = _mm512_mul_ps(y, scale);
  z = _mm512_mul_ps(z, scale);
}

inline void cross16(__m512 ax, __m512 ay, __m512 az, __m512 bx, __m512 by, __m512 bz, __m512& x,
                    __m512& y, __m512& z) {
  x = _mm512_fmsub_ps(ay, bz, _mm512_mul_ps(az, by));
  y = _mm512_fmsub_ps(az, bx, _mm512_mul_ps(ax, bz));
  z = _mm512_fmsub_ps(ax, by, _mm512_mul_ps(ay, bx));
}

template <int kInfluences>
void lbs_blocks16(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
  for (std::size_t j = begin; j < end; j += 16) {
    __m512 m[16];
#pragma GCC unroll 16
    for (int i = 0; i < 16; ++i) {
      const BoneIndices<kInfluences> bones(a.bones + (j + i) * kInfluences);
      const float* weights = a.weights + (j + i) * kInfluences;
      __m512 blend = _mm512_mul_ps(_mm512_set1_ps(weights[0]), _mm512_load_ps(a.bone_data + std::size_t{kLbsBoneFloats} * bones[0]));
      for (int k = 1; k < kInfluences; ++k)
        blend = _mm512_fmadd_ps(_mm512_set1_ps(weights[k]), _mm512_load_ps(a.bone_data + std::size_t{kLbsBoneFloats} * bones[k]), blend);
      m[i] = blend;
    }
    transpose16x12(m);  // m00 m01 m02 t0 m10 m11 m12 t1 m20 m21 m22 t2
    __m512 x, y, z;
    deinterleave16(a.rest_positions + 3 * j, x, y, z);
    interleave16(_mm512_fmadd_ps(m[0], x, _mm512_fmadd_ps(m[1], y, _mm512_fmadd_ps(m[2], z, m[3]))),
                 _mm512_fmadd_ps(m[4], x, _mm512_fmadd_ps(m[5], y, _mm512_fmadd_ps(m[6], z, m[7]))),
                 _mm512_fmadd_ps(m[8], x, _mm512_fmadd_ps(m[9], y, _mm512_fmadd_ps(m[10], z, m[11]))),
                 a.positions + 3 * j);
    if (!a.rest_normals) continue;
    // Cofactor matrix (det·M⁻ᵀ) columns: c1×c2, c2×c0, c0×c1 of M's columns c.
    __m512 k0x, k0y, k0z, k1x, k1y, k1z, k2x, k2y, k2z;
    cross16(m[1], m[5], m[9], m[2], m[6], m[10], k0x, k0y, k0z);
    cross16(m[2], m[6], m[10], m[0], m[4], m[8], k1x, k1y, k1z);
    cross16(m[0], m[4], m[8], m[1], m[5], m[9], k2x, k2y, k2z);
    const __m512 det = _mm512_fmadd_ps(m[0], k0x, _mm512_fmadd_ps(m[4], k0y, _mm512_mul_ps(m[8], k0z)));
    const __m512 sign = _mm512_and_ps(det, _mm512_set1_ps(-0.0f));  // mirrored blends keep the side
    deinterleave16(a.rest_normals + 3 * j, x, y, z);
    __m512 nx = _mm512_fmadd_ps(k0x, x, _mm512_fmadd_ps(k1x, y, _mm512_mul_ps(k2x, z)));
    __m512 ny = _mm512_fmadd_ps(k0y, x, _mm512_fmadd_ps(k1y, y, _mm512_mul_ps(k2y, z)));
    __m512 nz = _mm512_fmadd_ps(k0z, x, _mm512_fmadd_ps(k1z, y, _mm512_mul_ps(k2z, z)));
    normalise16(nx, ny, nz);
    interleave16(_mm512_xor_ps(nx, sign), _mm512_xor_ps(ny, sign), _mm512_xor_ps(nz, sign), a.normals + 3 * j);
  }
}

template <int kInfluences>
struct Lbs16Loop {
  static void run(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
    lbs_blocks16<kInfluences>(a, begin, end);
  }
};

}  // namespace

void skin_lbs_avx512(const SkinKernelArgs& args) { run_blocks<Lbs16Loop, 16>(args, skin_lbs_scalar); }
void skin_dqs_avx512(const SkinKernelArgs& args) { run_blocks<DqsLoop>(args, skin_dqs_scalar); }

}  // namespace kinema

#pragma GCC diagnostic pop
#pragma GCC pop_options

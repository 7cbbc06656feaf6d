// The SIMD skinning kernels' body, 8 vertices per block in 256-bit registers.
// Not a normal header: skin_kernels_avx2.cpp and skin_kernels_avx512.cpp each
// include it once inside their own `#pragma GCC target` region and namespace,
// so one source gives an AVX2+FMA build (16 registers) and an AVX-512VL build
// (32 registers). The AVX-512 file has its own 16-vertex LBS loop and uses
// this one's DQS. The scalar kernels finish each range's last vertices.
//
// Inputs and outputs: SkinKernelArgs (skin_kernels.h).

// A vertex's bone indices, the first eight read four at a time into general
// registers: one 64-bit load instead of four 16-bit ones, since the blend's
// loads (bone records, broadcast weights, indices) are what an LBS block
// waits on. A partial quad is read index by index (a 6-byte copy into a
// 64-bit word stalls store forwarding: 3× slower at 3 influences), and so are
// wider rows, where the shifts cost more than the loads they save.
template <int kInfluences>
class BoneIndices {
 public:
  explicit BoneIndices(const std::uint16_t* bones) : bones_(bones) {
    for (int q = 0; q < kQuads; ++q) __builtin_memcpy(&quads_[q], bones + 4 * q, sizeof(std::uint64_t));
  }
  std::size_t operator[](int k) const {
    return k < 4 * kQuads ? (quads_[k / 4] >> (16 * (k % 4))) & 0xffff : bones_[k];
  }

 private:
  static constexpr int kQuads = kInfluences <= 8 ? kInfluences / 4 : 0;
  const std::uint16_t* bones_;
  std::uint64_t quads_[kQuads > 0 ? kQuads : 1];
};

// Three registers of 8 interleaved xyz triples hold x at lanes {0,3,6} of the
// first, {1,4,7} of the second and {2,5} of the third (y and z shifted by one):
// two blends gather a component, one permute puts it in vertex order.
constexpr int kLanes036 = 0x49, kLanes147 = 0x92, kLanes25 = 0x24;

inline void deinterleave(const float* xyz, __m256& x, __m256& y, __m256& z) {
  const __m256 v0 = _mm256_loadu_ps(xyz), v1 = _mm256_loadu_ps(xyz + 8), v2 = _mm256_loadu_ps(xyz + 16);
  x = _mm256_blend_ps(_mm256_blend_ps(v0, v1, kLanes147), v2, kLanes25);
  y = _mm256_blend_ps(_mm256_blend_ps(v0, v1, kLanes25), v2, kLanes036);
  z = _mm256_blend_ps(_mm256_blend_ps(v0, v1, kLanes036), v2, kLanes147);
  x = _mm256_permutevar8x32_ps(x, _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
  y = _mm256_permutevar8x32_ps(y, _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
  z = _mm256_permutevar8x32_ps(z, _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}

inline void interleave(__m256 x, __m256 y, __m256 z, float* xyz) {
  x = _mm256_permutevar8x32_ps(x, _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
  y = _mm256_permutevar8x32_ps(y, _mm256_setr_epi32(5, 0, 3, 6, 1, 4, 7, 2));
  z = _mm256_permutevar8x32_ps(z, _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
  _mm256_storeu_ps(xyz, _mm256_blend_ps(_mm256_blend_ps(x, y, kLanes147), z, kLanes25));
  _mm256_storeu_ps(xyz + 8, _mm256_blend_ps(_mm256_blend_ps(x, y, kLanes25), z, kLanes036));
  _mm256_storeu_ps(xyz + 16, _mm256_blend_ps(_mm256_blend_ps(x, y, kLanes036), z, kLanes147));
}

// Rows r[0..7] become columns: r[c] lane i = old r[i] lane c.
inline void transpose8(__m256 r[8]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 s0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
  r[0] = _mm256_permute2f128_ps(s0, s4, 0x20);
  r[1] = _mm256_permute2f128_ps(s1, s5, 0x20);
  r[2] = _mm256_permute2f128_ps(s2, s6, 0x20);
  r[3] = _mm256_permute2f128_ps(s3, s7, 0x20);
  r[4] = _mm256_permute2f128_ps(s0, s4, 0x31);
  r[5] = _mm256_permute2f128_ps(s1, s5, 0x31);
  r[6] = _mm256_permute2f128_ps(s2, s6, 0x31);
  r[7] = _mm256_permute2f128_ps(s3, s7, 0x31);
}

// Four rows [a_i | b_i] become four columns, lanes 0..3 from the a's, 4..7 from the b's.
inline void transpose4x2(__m256 r[4]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  r[0] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  r[1] = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  r[2] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  r[3] = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
}

// x·(1/|v|) for the three components, 0 for a zero vector. rsqrt plus one
// Newton step is accurate to about 1e-7, well inside the normals' tolerance.
inline void normalise(__m256& x, __m256& y, __m256& z) {
  const __m256 length2 = _mm256_fmadd_ps(x, x, _mm256_fmadd_ps(y, y, _mm256_mul_ps(z, z)));
  const __m256 estimate = _mm256_rsqrt_ps(length2);
  const __m256 refined = _mm256_mul_ps(
      _mm256_mul_ps(_mm256_set1_ps(0.5f), estimate),
      _mm256_fnmadd_ps(_mm256_mul_ps(length2, estimate), estimate, _mm256_set1_ps(3.0f)));
  const __m256 scale = _mm256_and_ps(refined, _mm256_cmp_ps(length2, _mm256_set1_ps(1e-30f), _CMP_GT_OQ));
  x = _mm256_mul_ps(x, scale);
  y = _mm256_mul_ps(y, scale);
  z = _mm256_mul_ps(z, scale);
}

inline void cross(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by, __m256 bz, __m256& x,
                  __m256& y, __m256& z) {
  x = _mm256_fmsub_ps(ay, bz, _mm256_mul_ps(az, by));
  y = _mm256_fmsub_ps(az, bx, _mm256_mul_ps(ax, bz));
  z = _mm256_fmsub_ps(ax, by, _mm256_mul_ps(ay, bx));
}

template <int kInfluences>
void lbs_blocks(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
  for (std::size_t j = begin; j < end; j += 8) {
    __m256 top[8];     // per vertex: rows 0 and 1 of the blended matrix
    __m256 bottom[4];  // row 2 of vertices i and i + 4
    __m128 row2[8];
    // Unrolled, so the eight accumulators stay in registers, not on the stack.
#pragma GCC unroll 8
    for (int i = 0; i < 8; ++i) {
      const BoneIndices<kInfluences> bones(a.bones + (j + i) * kInfluences);
      const float* weights = a.weights + (j + i) * kInfluences;
      const float* m = a.bone_data + std::size_t{kLbsBoneFloats} * bones[0];
      __m256 w = _mm256_broadcast_ss(weights);
      __m256 acc = _mm256_mul_ps(w, _mm256_load_ps(m));
      __m128 acc2 = _mm_mul_ps(_mm256_castps256_ps128(w), _mm_load_ps(m + 8));
      for (int k = 1; k < kInfluences; ++k) {
        m = a.bone_data + std::size_t{kLbsBoneFloats} * bones[k];
        w = _mm256_broadcast_ss(weights + k);
        acc = _mm256_fmadd_ps(w, _mm256_load_ps(m), acc);
        acc2 = _mm_fmadd_ps(_mm256_castps256_ps128(w), _mm_load_ps(m + 8), acc2);
      }
      top[i] = acc;
      row2[i] = acc2;
    }
    for (int i = 0; i < 4; ++i) bottom[i] = _mm256_set_m128(row2[i + 4], row2[i]);
    transpose8(top);  // m00 m01 m02 t0 m10 m11 m12 t1
    transpose4x2(bottom);  // m20 m21 m22 t2
    __m256 x, y, z;
    deinterleave(a.rest_positions + 3 * j, x, y, z);
    interleave(_mm256_fmadd_ps(top[0], x, _mm256_fmadd_ps(top[1], y, _mm256_fmadd_ps(top[2], z, top[3]))),
               _mm256_fmadd_ps(top[4], x, _mm256_fmadd_ps(top[5], y, _mm256_fmadd_ps(top[6], z, top[7]))),
               _mm256_fmadd_ps(bottom[0], x, _mm256_fmadd_ps(bottom[1], y, _mm256_fmadd_ps(bottom[2], z, bottom[3]))),
               a.positions + 3 * j);
    if (!a.rest_normals) continue;
    // Cofactor matrix (det·M⁻ᵀ) columns: c1×c2, c2×c0, c0×c1 of M's columns c.
    __m256 k0x, k0y, k0z, k1x, k1y, k1z, k2x, k2y, k2z;
    cross(top[1], top[5], bottom[1], top[2], top[6], bottom[2], k0x, k0y, k0z);
    cross(top[2], top[6], bottom[2], top[0], top[4], bottom[0], k1x, k1y, k1z);
    cross(top[0], top[4], bottom[0], top[1], top[5], bottom[1], k2x, k2y, k2z);
    const __m256 det = _mm256_fmadd_ps(top[0], k0x, _mm256_fmadd_ps(top[4], k0y, _mm256_mul_ps(bottom[0], k0z)));
    const __m256 sign = _mm256_and_ps(det, _mm256_set1_ps(-0.0f));  // mirrored blends keep the side
    deinterleave(a.rest_normals + 3 * j, x, y, z);
    __m256 nx = _mm256_fmadd_ps(k0x, x, _mm256_fmadd_ps(k1x, y, _mm256_mul_ps(k2x, z)));
    __m256 ny = _mm256_fmadd_ps(k0y, x, _mm256_fmadd_ps(k1y, y, _mm256_mul_ps(k2y, z)));
    __m256 nz = _mm256_fmadd_ps(k0z, x, _mm256_fmadd_ps(k1z, y, _mm256_mul_ps(k2z, z)));
    normalise(nx, ny, nz);
    interleave(_mm256_xor_ps(nx, sign), _mm256_xor_ps(ny, sign), _mm256_xor_ps(nz, sign), a.normals + 3 * j);
  }
}

// The weights of 8 consecutive vertices, one register per slot, in vertex
// order. (A gather instruction here took half of the DQS run time.)
template <int kInfluences>
inline void slot_weights(const float* weights, __m256 out[kInfluences]) {
  if constexpr (kInfluences == 8) {
    for (int i = 0; i < 8; ++i) out[i] = _mm256_loadu_ps(weights + 8 * i);
    transpose8(out);
  } else if constexpr (kInfluences == 4) {
    for (int i = 0; i < 4; ++i) out[i] = _mm256_loadu2_m128(weights + 4 * (i + 4), weights + 4 * i);
    transpose4x2(out);
  } else {
    const float* w = weights;
    constexpr int I = kInfluences;
    for (int k = 0; k < I; ++k)
      out[k] = _mm256_setr_ps(w[k], w[I + k], w[2 * I + k], w[3 * I + k], w[4 * I + k], w[5 * I + k],
                              w[6 * I + k], w[7 * I + k]);
  }
}

template <int kInfluences>
void dqs_blocks(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
  const __m256 sign_bit = _mm256_set1_ps(-0.0f);
  for (std::size_t j = begin; j < end; j += 8) {
    // Slot by slot: the 8 vertices' bone quaternions, transposed, so the
    // antipodality test is 4 FMAs for 8 vertices rather than a horizontal
    // dot product per vertex.
    const std::uint16_t* bones = a.bones + j * kInfluences;
    const float* weights = a.weights + j * kInfluences;
    __m256 q[8], first[4];  // SoA components: ux uy uz w dx dy dz dw
    __m256 slot_weight[kInfluences];
    slot_weights<kInfluences>(weights, slot_weight);
    for (int k = 0; k < kInfluences; ++k) {
      __m256 bone[8];
      for (int i = 0; i < 8; ++i) bone[i] = _mm256_load_ps(a.bone_data + std::size_t{kDqsBoneFloats} * bones[i * kInfluences + k]);
      transpose8(bone);
      __m256 w = slot_weight[k];
      if (k == 0) {
        for (int c = 0; c < 4; ++c) first[c] = bone[c];
        for (int c = 0; c < 8; ++c) q[c] = _mm256_mul_ps(w, bone[c]);
        continue;
      }
      const __m256 dot = _mm256_fmadd_ps(bone[0], first[0], _mm256_fmadd_ps(bone[1], first[1],
                         _mm256_fmadd_ps(bone[2], first[2], _mm256_mul_ps(bone[3], first[3]))));
      // Antipodality: blend on the first's side; flip the weight's sign, not the bone.
      w = _mm256_xor_ps(w, _mm256_and_ps(dot, sign_bit));
      for (int c = 0; c < 8; ++c) q[c] = _mm256_fmadd_ps(w, bone[c], q[c]);
    }
    __m256 ux = q[0], uy = q[1], uz = q[2], w = q[3], dx = q[4], dy = q[5], dz = q[6], dw = q[7];
    const __m256 norm2 = _mm256_fmadd_ps(ux, ux, _mm256_fmadd_ps(uy, uy, _mm256_fmadd_ps(uz, uz, _mm256_mul_ps(w, w))));
    const __m256 estimate = _mm256_rsqrt_ps(norm2);
    __m256 inv = _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), estimate),
                               _mm256_fnmadd_ps(_mm256_mul_ps(norm2, estimate), estimate, _mm256_set1_ps(3.0f)));
    inv = _mm256_and_ps(inv, _mm256_cmp_ps(norm2, _mm256_set1_ps(1e-30f), _CMP_GT_OQ));
    ux = _mm256_mul_ps(ux, inv), uy = _mm256_mul_ps(uy, inv), uz = _mm256_mul_ps(uz, inv), w = _mm256_mul_ps(w, inv);
    dx = _mm256_mul_ps(dx, inv), dy = _mm256_mul_ps(dy, inv), dz = _mm256_mul_ps(dz, inv), dw = _mm256_mul_ps(dw, inv);
    // Translation 2·vec(dual·real*) = 2(w·d − dw·u + u × d).
    __m256 tx, ty, tz;
    cross(ux, uy, uz, dx, dy, dz, tx, ty, tz);
    const __m256 two = _mm256_set1_ps(2.0f);
    tx = _mm256_mul_ps(two, _mm256_fmadd_ps(w, dx, _mm256_fnmadd_ps(dw, ux, tx)));
    ty = _mm256_mul_ps(two, _mm256_fmadd_ps(w, dy, _mm256_fnmadd_ps(dw, uy, ty)));
    tz = _mm256_mul_ps(two, _mm256_fmadd_ps(w, dz, _mm256_fnmadd_ps(dw, uz, tz)));
    // Rotation: v' = v + 2u × (u × v + w·v).
    auto rotate = [&](__m256& x, __m256& y, __m256& z) {
      __m256 cx, cy, cz, rx, ry, rz;
      cross(ux, uy, uz, x, y, z, cx, cy, cz);
      cross(ux, uy, uz, _mm256_fmadd_ps(w, x, cx), _mm256_fmadd_ps(w, y, cy), _mm256_fmadd_ps(w, z, cz), rx, ry, rz);
      x = _mm256_fmadd_ps(two, rx, x);
      y = _mm256_fmadd_ps(two, ry, y);
      z = _mm256_fmadd_ps(two, rz, z);
    };
    __m256 x, y, z;
    deinterleave(a.rest_positions + 3 * j, x, y, z);
    rotate(x, y, z);
    interleave(_mm256_add_ps(x, tx), _mm256_add_ps(y, ty), _mm256_add_ps(z, tz), a.positions + 3 * j);
    if (!a.rest_normals) continue;
    deinterleave(a.rest_normals + 3 * j, x, y, z);
    rotate(x, y, z);
    normalise(x, y, z);
    interleave(x, y, z, a.normals + 3 * j);
  }
}

using BlockLoop = void (*)(const SkinKernelArgs&, std::size_t, std::size_t);

template <int kInfluences>
struct LbsLoop {
  static void run(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
    lbs_blocks<kInfluences>(a, begin, end);
  }
};

template <int kInfluences>
struct DqsLoop {
  static void run(const SkinKernelArgs& a, std::size_t begin, std::size_t end) {
    dqs_blocks<kInfluences>(a, begin, end);
  }
};

template <template <int> class Loop>
BlockLoop block_loop(int influences) {
  switch (influences) {
    case 1: return Loop<1>::run;
    case 2: return Loop<2>::run;
    case 3: return Loop<3>::run;
    case 4: return Loop<4>::run;
    case 5: return Loop<5>::run;
    case 6: return Loop<6>::run;
    case 7: return Loop<7>::run;
    case 8: return Loop<8>::run;
    case 12: return Loop<12>::run;
    case 16: return Loop<16>::run;
    case 24: return Loop<24>::run;
    default: return Loop<32>::run;  // the strides of compact_influence_stride()
  }
}

// Whole blocks of kBlock vertices in SIMD, the rest in the scalar kernel.
template <template <int> class Loop, std::size_t kBlock = 8>
void run_blocks(const SkinKernelArgs& a, void (*scalar)(const SkinKernelArgs&)) {
  const std::size_t blocks_end = a.begin + (a.end - a.begin) / kBlock * kBlock;
  block_loop<Loop>(a.influences)(a, a.begin, blocks_end);
  SkinKernelArgs tail = a;
  tail.begin = blocks_end;
  scalar(tail);
}

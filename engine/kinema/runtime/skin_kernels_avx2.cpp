// AVX2 + FMA kernels (see skin_simd_kernels.h), called only when the CPU has them.
#include <immintrin.h>

#include "kinema/runtime/skin_kernels.h"

#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace kinema {
namespace {
#include "kinema/runtime/skin_simd_kernels.h"
}  // namespace

// Validate() reads every bone index on every run: at memory speed here, it
// costs a few percent of a skinning pass instead of a fifth.
std::uint16_t skin_max_bone_avx2(const std::uint16_t* bones, std::size_t count) {
  __m256i largest[4] = {_mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256(),
                        _mm256_setzero_si256()};
  std::size_t i = 0;
  for (; i + 64 <= count; i += 64)
    for (int r = 0; r < 4; ++r)
      largest[r] = _mm256_max_epu16(largest[r], _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bones + i + 16 * r)));
  const __m256i all = _mm256_max_epu16(_mm256_max_epu16(largest[0], largest[1]), _mm256_max_epu16(largest[2], largest[3]));
  __m128i half = _mm_max_epu16(_mm256_castsi256_si128(all), _mm256_extracti128_si256(all, 1));
  // minpos finds the smallest of 8 words: the largest is the complement's smallest.
  half = _mm_minpos_epu16(_mm_xor_si128(half, _mm_set1_epi16(-1)));
  const std::uint16_t vectors = static_cast<std::uint16_t>(~_mm_extract_epi16(half, 0));
  const std::uint16_t rest = skin_max_bone_scalar(bones + i, count - i);
  return vectors > rest ? vectors : rest;
}

void skin_lbs_avx2(const SkinKernelArgs& args) { run_blocks<LbsLoop>(args, skin_lbs_scalar); }
void skin_dqs_avx2(const SkinKernelArgs& args) { run_blocks<DqsLoop>(args, skin_dqs_scalar); }

}  // namespace kinema

#pragma GCC pop_options

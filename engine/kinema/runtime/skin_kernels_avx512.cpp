// AVX-512 (F, VL, DQ, BW) kernels, called only when the CPU has them: the body
// of skin_simd_kernels.h with 32 registers, and LBS blending a bone's whole
// 16-float record with one 512-bit FMA per influence.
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
#define KINEMA_SKIN_ZMM_BLEND
#include "kinema/runtime/skin_simd_kernels.h"
}  // namespace

void skin_lbs_avx512(const SkinKernelArgs& args) { run_blocks<LbsLoop>(args, skin_lbs_scalar); }
void skin_dqs_avx512(const SkinKernelArgs& args) { run_blocks<DqsLoop>(args, skin_dqs_scalar); }

}  // namespace kinema

#pragma GCC diagnostic pop
#pragma GCC pop_options

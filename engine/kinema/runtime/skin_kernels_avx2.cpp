// AVX2 + FMA kernels (the body is skin_simd_kernels.h), called only when the CPU has them.
#include <immintrin.h>

#include "kinema/runtime/skin_kernels.h"

#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace kinema {
namespace {
#include "kinema/runtime/skin_simd_kernels.h"
}  // namespace

void skin_lbs_avx2(const SkinKernelArgs& args) { run_blocks<LbsLoop>(args, skin_lbs_scalar); }
void skin_dqs_avx2(const SkinKernelArgs& args) { run_blocks<DqsLoop>(args, skin_dqs_scalar); }

}  // namespace kinema

#pragma GCC pop_options

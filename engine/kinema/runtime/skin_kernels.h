#pragma once
// The inner loops of SkinJob, one set per instruction-set path. Internal to
// skin_job.cpp (which validates, prepares the bone data and splits threads).
//
// Inputs (SkinKernelArgs):
//   bones, weights   #V·influences compact influences (compact_skin.h)
//   rest_positions   #V·3 floats; rest_normals #V·3 floats or null
//   bone_data        per palette entry, 64-byte aligned:
//                      LBS  16 floats: the palette's 3 rows of 4, then 4 of padding
//                      DQS   8 floats: real (x, y, z, w), dual (x, y, z, w), unit
//   [begin, end)     the vertex range this call skins
// Outputs:
//   positions, normals  #V·3 floats in the range [begin, end) (normals when rest_normals)
#include <cstddef>
#include <cstdint>

namespace kinema {

struct SkinKernelArgs {
  const std::uint16_t* bones = nullptr;
  const float* weights = nullptr;
  int influences = 0;
  const float* rest_positions = nullptr;
  const float* rest_normals = nullptr;
  const float* bone_data = nullptr;
  float* positions = nullptr;
  float* normals = nullptr;
  std::size_t begin = 0, end = 0;
};

constexpr int kLbsBoneFloats = 16;
constexpr int kDqsBoneFloats = 8;

void skin_lbs_scalar(const SkinKernelArgs& args);
void skin_dqs_scalar(const SkinKernelArgs& args);
void skin_lbs_avx2(const SkinKernelArgs& args);
void skin_dqs_avx2(const SkinKernelArgs& args);
void skin_lbs_avx512(const SkinKernelArgs& args);
void skin_dqs_avx512(const SkinKernelArgs& args);

}  // namespace kinema

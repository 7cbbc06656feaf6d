#pragma once
// Fast CPU skinning on compact influences, linear blend (LBS) or dual
// quaternion (DQS, Kavan et al. 2008), single precision, SIMD and threads.
// skin_reference() is the double-precision reference every fast path (CPU
// and GPU) is tested against.
//
// The instruction set is picked at run time (AVX-512, else AVX2+FMA, else
// plain scalar code), so the portable build uses the best the CPU has; `simd`
// forces one path (tests cover each). `threads` parts of the mesh run on the
// process's shared pool (thread_pool.h), the calling thread among them;
// meshes too small to gain from threads run on the calling thread whatever
// `threads` says. skin_job.cpp documents
// the kernels' data layout.
//
// Validate() rejects, with a kinema::Error naming the rule:
//   - a null skin, rest_positions, positions or palette pointer, zero vertices
//   - skin->influences not one of compact_influence_stride()'s strides
//     (1..8, 12, 16, 24, 32), or bones/weights arrays whose sizes differ
//   - a bone index ≥ palette_bones (the palette has #bones + 1 entries)
//   - normals requested (rest_normals set) without an output, or the reverse
//   - threads < 1
//   - a forced `simd` path this CPU lacks
// Run() validates first and writes nothing when invalid.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"
#include "kinema/runtime/compact_skin.h"

namespace kinema {

enum class SkinningMethod { Lbs, Dqs };

const char* skinning_method_name(SkinningMethod method);  // "lbs", "dqs"
bool parse_skinning_method(const std::string& name, SkinningMethod& method);

// Instruction-set paths of the fast skinning kernels.
enum class SkinSimd { Automatic, Scalar, Avx2, Avx512 };

const char* skin_simd_name(SkinSimd simd);  // "automatic", "scalar", "avx2", "avx512"
bool skin_simd_supported(SkinSimd simd);    // this CPU can run it (Automatic: always)
SkinSimd skin_simd_best();                  // what Automatic picks on this CPU

struct SkinJob {
  // Inputs
  SkinningMethod method = SkinningMethod::Lbs;
  const CompactSkin* skin = nullptr;     // #V vertices' influences
  const float* rest_positions = nullptr; // #V·3, rest space
  const float* rest_normals = nullptr;   // #V·3 unit normals, or null for positions only
  const float* palette = nullptr;        // palette_bones·12, see bone_palette.h
  std::size_t palette_bones = 0;         // #bones + 1
  int threads = 1;
  SkinSimd simd = SkinSimd::Automatic;

  // Outputs
  float* positions = nullptr;  // #V·3, pose space
  float* normals = nullptr;    // #V·3 unit normals, when rest_normals is set

  void Validate() const;
  void Run() const;
};

// Double-precision reference skinning of a model's rest mesh.
//
// Inputs:
//   method  LBS or DQS
//   skin    #V compact influences
//   V, N    #V×3 rest positions and unit normals (N may have 0 rows: positions only)
//   T       #bones pose transforms; bone index #bones is the identity.
//           LBS: the blend Σ w·T divided by Σ w in double (the stored float
//           weights sum to 1 only to about 1e-7); normals by the inverse
//           transpose of the blended 3×3 matrix.
//           DQS: dual_quaternion_from_transform (polar rotation, translation)
// Outputs:
//   U, NU   #V×3 posed positions and unit normals (NU has N's rows)
void skin_reference(SkinningMethod method, const CompactSkin& skin, const Eigen::MatrixXd& V,
                    const Eigen::MatrixXd& N, const Transforms& T, Eigen::MatrixXd& U,
                    Eigen::MatrixXd& NU);

}  // namespace kinema

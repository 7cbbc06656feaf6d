// SkinJob: validation, per-run bone data, dispatch and threads, and the
// double-precision reference.
//
// Kernel layout (skin_kernels.h). The compact influences and the rest mesh are
// read as they are (the GPU shares that layout). Each Run() turns the palette
// into 64-byte aligned per-bone records, a few kilobytes: for LBS the three
// rows padded to 16 floats, so one bone is one cache line; for DQS the unit
// dual quaternion, computed in double precision. LBS blends each vertex's bone
// records with broadcast weights, then transposes a block of vertices into one
// register per matrix entry: 16 vertices with one 512-bit FMA per influence on
// AVX-512, 8 with a 256- and a 128-bit one on AVX2. DQS loads each slot's 8
// dual quaternions and transposes them first, so the antipodality test is a
// SoA dot product. Both then transform, normalise and re-interleave positions
// and normals a block at a time; the scalar kernel does the last few vertices
// of each range. Streaming (non-temporal) stores were tried twice, the second
// time with whole aligned cache lines per block, and were slower both times,
// so outputs go through the cache.
#include "kinema/runtime/skin_job.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "kinema/runtime/dual_quaternion.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/skin_kernels.h"
#include "kinema/runtime/thread_pool.h"

namespace kinema {

namespace {

// Below this many vertices per thread, starting a thread costs more than it saves.
constexpr std::size_t kMinVerticesPerThread = 32768;

// Thread ranges start on multiples of this, so SIMD blocks never straddle two threads.
constexpr std::size_t kRangeAlignment = 16;

void reject(const std::string& problem) { throw Error("skin job", "", problem); }

// A float buffer whose data() is 64-byte aligned.
class AlignedFloats {
 public:
  explicit AlignedFloats(std::size_t count) : storage_(count + 16, 0.0f) {}
  float* data() {
    const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
    return storage_.data() + ((64 - address % 64) % 64) / sizeof(float);
  }

 private:
  std::vector<float> storage_;
};

void prepare_lbs(const float* palette, std::size_t bones, float* out) {
  for (std::size_t i = 0; i < bones; ++i) {
    std::copy(palette + 12 * i, palette + 12 * i + 12, out + kLbsBoneFloats * i);
    std::fill(out + kLbsBoneFloats * i + 12, out + kLbsBoneFloats * (i + 1), 0.0f);
  }
}

void prepare_dqs(const float* palette, std::size_t bones, float* out) {
  for (std::size_t i = 0; i < bones; ++i) {
    Eigen::Affine3d T = Eigen::Affine3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = palette[12 * i + 4 * r + c];
    const DualQuaternion Q = dual_quaternion_from_transform(T);
    const double values[8] = {Q.real.x(), Q.real.y(), Q.real.z(), Q.real.w(),
                              Q.dual.x(), Q.dual.y(), Q.dual.z(), Q.dual.w()};
    for (int e = 0; e < 8; ++e) out[kDqsBoneFloats * i + e] = static_cast<float>(values[e]);
  }
}

using Kernel = void (*)(const SkinKernelArgs&);

Kernel pick_kernel(SkinningMethod method, SkinSimd simd) {
  const bool lbs = method == SkinningMethod::Lbs;
  switch (simd) {
    case SkinSimd::Avx512: return lbs ? skin_lbs_avx512 : skin_dqs_avx512;
    case SkinSimd::Avx2: return lbs ? skin_lbs_avx2 : skin_dqs_avx2;
    default: return lbs ? skin_lbs_scalar : skin_dqs_scalar;
  }
}

}  // namespace

const char* skinning_method_name(SkinningMethod method) {
  return method == SkinningMethod::Dqs ? "dqs" : "lbs";
}

bool parse_skinning_method(const std::string& name, SkinningMethod& method) {
  if (name == "lbs") method = SkinningMethod::Lbs;
  else if (name == "dqs") method = SkinningMethod::Dqs;
  else return false;
  return true;
}

const char* skin_simd_name(SkinSimd simd) {
  switch (simd) {
    case SkinSimd::Scalar: return "scalar";
    case SkinSimd::Avx2: return "avx2";
    case SkinSimd::Avx512: return "avx512";
    default: return "automatic";
  }
}

bool skin_simd_supported(SkinSimd simd) {
  switch (simd) {
    case SkinSimd::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SkinSimd::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
             skin_simd_supported(SkinSimd::Avx2);
    default: return true;
  }
}

SkinSimd skin_simd_best() {
  if (skin_simd_supported(SkinSimd::Avx512)) return SkinSimd::Avx512;
  if (skin_simd_supported(SkinSimd::Avx2)) return SkinSimd::Avx2;
  return SkinSimd::Scalar;
}

void SkinJob::Validate() const {
  if (!skin) reject("no skin (null pointer)");
  if (!rest_positions) reject("no rest positions (null pointer)");
  if (!positions) reject("no output positions (null pointer)");
  if (!palette) reject("no bone palette (null pointer)");
  if (skin->influences < 1 || skin->influences > kMaxInfluences ||
      compact_influence_stride(skin->influences) != skin->influences)
    reject("influences per vertex is " + std::to_string(skin->influences) +
           ", not a stride the kernels have (1..8, 12, 16, 24, 32)");
  if (skin->bones().size() != skin->weights.size())
    reject("the skin has " + std::to_string(skin->bones().size()) + " bone indices but " +
           std::to_string(skin->weights.size()) + " weights");
  if (skin->vertex_count() == 0) reject("the skin has no vertices");
  if (skin->bones().size() % static_cast<std::size_t>(skin->influences) != 0)
    reject("the skin's influence arrays are not a whole number of vertices");
  if (skin->largest_bone() >= palette_bones)
    reject("bone index " + std::to_string(skin->largest_bone()) + " is outside the palette's " +
           std::to_string(palette_bones) + " entries");
  if (rest_normals && !normals) reject("rest normals given but no output for the normals");
  if (!rest_normals && normals) reject("output normals requested but no rest normals given");
  if (threads < 1) reject("threads is " + std::to_string(threads) + ", must be at least 1");
  if (!skin_simd_supported(simd))
    reject(std::string("this CPU cannot run the ") + skin_simd_name(simd) + " skinning path");
}

void SkinJob::Run() const {
  Validate();
  const std::size_t vertices = skin->vertex_count();
  const bool lbs = method == SkinningMethod::Lbs;
  // 16-bit indices reach at most 65536 entries; a longer palette's tail is never read.
  const std::size_t entries = std::min<std::size_t>(palette_bones, 65536);
  AlignedFloats bone_data(entries * (lbs ? kLbsBoneFloats : kDqsBoneFloats));
  if (lbs) prepare_lbs(palette, entries, bone_data.data());
  else prepare_dqs(palette, entries, bone_data.data());

  SkinKernelArgs args;
  args.bones = skin->bones().data();
  args.weights = skin->weights.data();
  args.influences = skin->influences;
  args.rest_positions = rest_positions;
  args.rest_normals = rest_normals;
  args.bone_data = bone_data.data();
  args.positions = positions;
  args.normals = normals;
  const Kernel kernel = pick_kernel(method, simd == SkinSimd::Automatic ? skin_simd_best() : simd);

  const std::size_t useful = std::max<std::size_t>(1, vertices / kMinVerticesPerThread);
  const std::size_t parts = std::min<std::size_t>(static_cast<std::size_t>(threads), useful);
  const std::size_t step = (vertices / parts + kRangeAlignment - 1) / kRangeAlignment * kRangeAlignment;
  ThreadPool::shared().run(parts, [&](std::size_t part) {
    SkinKernelArgs range = args;
    range.begin = std::min(vertices, part * step);
    range.end = part + 1 == parts ? vertices : std::min(vertices, (part + 1) * step);
    kernel(range);
  });
}

void skin_reference(SkinningMethod method, const CompactSkin& skin, const Eigen::MatrixXd& V,
                    const Eigen::MatrixXd& N, const Transforms& T, Eigen::MatrixXd& U,
                    Eigen::MatrixXd& NU) {
  const int influences = skin.influences;
  const Eigen::Index vertices = static_cast<Eigen::Index>(skin.vertex_count());
  auto bone = [&](std::size_t index) {
    return index < T.size() ? T[index] : Eigen::Affine3d::Identity();
  };
  std::vector<DualQuaternion> Q;
  if (method == SkinningMethod::Dqs)
    for (std::size_t i = 0; i <= T.size(); ++i) Q.push_back(dual_quaternion_from_transform(bone(i)));
  U.resize(vertices, 3);
  NU.resize(N.rows(), 3);
  for (Eigen::Index j = 0; j < vertices; ++j) {
    Eigen::Matrix3d L;  // maps normals, up to scale
    if (method == SkinningMethod::Lbs) {
      // Divided by the weights' sum in double: stored as floats they sum to 1
      // only within about 1e-7, which would shift vertices far from the origin.
      Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
      double sum = 0.0;
      for (int k = 0; k < influences; ++k) {
        M += skin.weights[j * influences + k] * bone(skin.bones()[j * influences + k]).matrix().topRows<3>();
        sum += skin.weights[j * influences + k];
      }
      M /= sum;
      U.row(j) = (M.leftCols<3>() * V.row(j).transpose() + M.col(3)).transpose();
      // The inverse transpose up to the positive factor |det|: the cofactor
      // matrix times sign(det). Unlike inverse() it stays finite where the
      // blend is singular (an LBS joint twisted by 180°): such normals are 0.
      const Eigen::Matrix3d A = M.leftCols<3>();
      L.col(0) = A.col(1).cross(A.col(2));
      L.col(1) = A.col(2).cross(A.col(0));
      L.col(2) = A.col(0).cross(A.col(1));
      if (A.determinant() < 0.0) L = -L;
    } else {
      DualQuaternion blend;
      blend.real = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);
      const Eigen::Quaterniond& first = Q[skin.bones()[j * influences]].real;
      for (int k = 0; k < influences; ++k) {
        const DualQuaternion& q = Q[skin.bones()[j * influences + k]];
        const double w = skin.weights[j * influences + k] * (q.real.dot(first) < 0.0 ? -1.0 : 1.0);
        blend.real.coeffs() += w * q.real.coeffs();
        blend.dual.coeffs() += w * q.dual.coeffs();
      }
      const Eigen::Isometry3d M = transform_from_dual_quaternion(blend);
      U.row(j) = (M * Eigen::Vector3d(V.row(j).transpose())).transpose();
      L = M.linear();
    }
    if (j < N.rows()) NU.row(j) = (L * N.row(j).transpose()).normalized().transpose();
  }
}

}  // namespace kinema

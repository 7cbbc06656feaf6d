// CPU skinning throughput in vertices per second (items_per_second).
//
// Synthetic rig, fixed seed: 1,000,000 vertices, 64 bones with random rigid
// transforms, 4 influences per vertex (distinct random bones, random positive
// weights summing to 1), random unit normals. Names read
//   skin/<lbs|dqs>/<positions|normals>/threads:<N>[/simd:<path>]
// where no simd part means the path picked at run time; simd:scalar is the
// straightforward one-vertex-at-a-time compact float loop. The dense baseline,
// skin/lbs/positions/threads:1/dense_seed_10k, is the seed-style loop of
// linear_blend_skinning.h on a dense #V×64 weight matrix; it is so slow that
// it runs on the first 10,000 vertices only. The dense mesh kind,
//   skin/<lbs|dqs>/<positions|normals>/threads:<N>/dense18
// is the same rig with 18 influences per vertex (a bounded-biharmonic course
// rig's count, some weights small negatives), in the compact skin's 24 slots.
// The character kind,
//   skin/<lbs|dqs>/<positions|normals>/threads:<N>/v65536
// is the 4-influence rig cut to 65,536 vertices (a game character's size, two
// threads' worth of the job's smallest part), where starting threads for each
// Run would cost as much as the skinning.
// Results: docs/benchmarks.md (CPU skinning).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/skin_job.h"
#include "synthetic_rig.h"

namespace {

using kinema::bench::kBones;
using kinema::bench::SyntheticRig;
constexpr int kInfluences = 4;
constexpr int kDenseInfluences = 18, kDenseSlots = 24;  // compact_influence_stride(18)
constexpr std::size_t kDenseVertices = 10000;

const SyntheticRig& rig() {
  static const SyntheticRig instance(kInfluences, kInfluences);
  return instance;
}

const SyntheticRig& dense_rig() {
  static const SyntheticRig instance(kDenseInfluences, kDenseSlots);
  return instance;
}

constexpr std::size_t kCharacterVertices = 65536;
const SyntheticRig& character_rig() {
  static const SyntheticRig instance(kInfluences, kInfluences, kCharacterVertices);
  return instance;
}

enum class Mesh { Sparse, Dense, Character };

void skin(benchmark::State& state, kinema::SkinningMethod method, bool with_normals, int threads,
          kinema::SkinSimd simd, Mesh mesh) {
  if (!kinema::skin_simd_supported(simd)) {
    state.SkipWithError("this CPU lacks the path");
    return;
  }
  const SyntheticRig& chosen = mesh == Mesh::Dense ? dense_rig() : mesh == Mesh::Character ? character_rig() : rig();
  SyntheticRig& r = const_cast<SyntheticRig&>(chosen);  // outputs only
  kinema::SkinJob job;
  job.method = method;
  job.skin = &r.skin;
  job.rest_positions = r.rest.data();
  job.rest_normals = with_normals ? r.rest_normals.data() : nullptr;
  job.palette = r.palette.data();
  job.palette_bones = r.palette.size() / 12;
  job.threads = threads;
  job.simd = simd;
  job.positions = r.positions.data();
  job.normals = with_normals ? r.normals.data() : nullptr;
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(r.positions.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * r.skin.vertex_count()));
}

void dense_seed(benchmark::State& state) {
  const SyntheticRig& r = rig();
  kinema::Skeleton skeleton(kBones);
  for (int i = 0; i < kBones; ++i) skeleton[i].weight_index = i;
  Eigen::MatrixXd V(kDenseVertices, 3), W = Eigen::MatrixXd::Zero(kDenseVertices, kBones), U;
  for (std::size_t j = 0; j < kDenseVertices; ++j) {
    for (int c = 0; c < 3; ++c) V(j, c) = r.rest[3 * j + c];
    for (int k = 0; k < kInfluences; ++k) W(j, r.skin.bones()[j * kInfluences + k]) = r.skin.weights[j * kInfluences + k];
  }
  for (auto _ : state) {
    kinema::linear_blend_skinning(V, skeleton, r.T, W, U);
    benchmark::DoNotOptimize(U.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kDenseVertices));
}

const bool registered = [] {
  using kinema::SkinSimd;
  for (kinema::SkinningMethod method : {kinema::SkinningMethod::Lbs, kinema::SkinningMethod::Dqs})
    for (bool with_normals : {false, true})
      for (int threads : {1, 2})
        for (SkinSimd simd : {SkinSimd::Automatic, SkinSimd::Avx2, SkinSimd::Scalar}) {
          std::string name = std::string("skin/") + kinema::skinning_method_name(method) + "/" +
                             (with_normals ? "normals" : "positions") + "/threads:" + std::to_string(threads);
          if (simd != SkinSimd::Automatic) name += std::string("/simd:") + kinema::skin_simd_name(simd);
          benchmark::RegisterBenchmark(name.c_str(), skin, method, with_normals, threads, simd, Mesh::Sparse)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
          if (simd != SkinSimd::Automatic) continue;
          benchmark::RegisterBenchmark((name + "/dense18").c_str(), skin, method, with_normals, threads, simd, Mesh::Dense)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
          benchmark::RegisterBenchmark((name + "/v65536").c_str(), skin, method, with_normals, threads, simd, Mesh::Character)
              ->Unit(benchmark::kMicrosecond)
              ->UseRealTime();
        }
  benchmark::RegisterBenchmark("skin/lbs/positions/threads:1/dense_seed_10k", dense_seed)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  return true;
}();

}  // namespace

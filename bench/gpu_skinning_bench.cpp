// GPU compute skinning (GpuSkinner) against the CPU compact path (SkinJob),
// positions and normals, per frame, for 10k / 100k / 1M vertices.
//
// Synthetic rig, fixed seed: 64 bones with random rigid transforms, 4
// influences per vertex (distinct random bones, random positive weights
// summing to 1), random unit normals. Names read
//   gpu/<lbs|dqs>/vertices:<N>   upload the palette + dispatch + wait (wall
//                                clock), with counter dispatch_ms: the dispatch
//                                alone from GPU timestamps
//   cpu/<lbs|dqs>/vertices:<N>   SkinJob, one thread, best SIMD path
// The device is whatever Context picks (KINEMA_DEVICE overrides); validation
// stays off unless KINEMA_VALIDATION=1. Results: docs/benchmarks.md (GPU skinning).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/skin_job.h"

namespace {

constexpr int kBones = 64;
constexpr int kInfluences = 4;

struct Rig {
  kinema::Transforms T;
  kinema::CompactSkin skin;
  Eigen::MatrixXd V, N;
  std::vector<float> rest, rest_normals, palette, positions, normals;

  explicit Rig(std::size_t vertices) {
    std::mt19937 random(20080101u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.05, 1.0);
    for (int i = 0; i < kBones; ++i) {
      Eigen::Affine3d M(Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized());
      M.pretranslate(Eigen::Vector3d(unit(random), unit(random), unit(random)));
      T.push_back(M);
    }
    kinema::bone_palette(T, palette);
    V.resize(vertices, 3);
    N.resize(vertices, 3);
    std::vector<std::vector<int>> bones(vertices);
    std::vector<std::vector<double>> weights(vertices);
    std::uniform_int_distribution<int> bone(0, kBones - 1);
    for (std::size_t j = 0; j < vertices; ++j) {
      V.row(j) = Eigen::Vector3d(unit(random), unit(random), unit(random));
      N.row(j) = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
      while (bones[j].size() < std::size_t(kInfluences)) {
        const int b = bone(random);
        if (std::find(bones[j].begin(), bones[j].end(), b) != bones[j].end()) continue;
        bones[j].push_back(b);
        weights[j].push_back(positive(random));
      }
    }
    kinema::build_compact_skin(kinema::Skeleton(kBones), V, bones, weights, kInfluences, skin);
    rest.resize(vertices * 3);
    rest_normals.resize(vertices * 3);
    for (std::size_t j = 0; j < vertices; ++j)
      for (int c = 0; c < 3; ++c) {
        rest[j * 3 + c] = float(V(j, c));
        rest_normals[j * 3 + c] = float(N(j, c));
      }
    positions.resize(vertices * 3);
    normals.resize(vertices * 3);
  }
};

const Rig& rig(std::size_t vertices) {
  static std::map<std::size_t, std::unique_ptr<Rig>> rigs;
  auto& slot = rigs[vertices];
  if (!slot) slot = std::make_unique<Rig>(vertices);
  return *slot;
}

kinema::gpu::Context& context() {
  static kinema::gpu::Context context;
  return context;
}

void gpu_skinning(benchmark::State& state, kinema::SkinningMethod method) {
  const Rig& r = rig(std::size_t(state.range(0)));
  kinema::gpu::GpuSkinner skinner(context());
  skinner.upload(r.skin, r.V, r.N, kBones);
  skinner.set_method(method);
  double dispatch_ms = 0.0;
  for (auto _ : state) {
    skinner.skin(r.T);
    dispatch_ms += skinner.last_dispatch_ms();
  }
  state.counters["dispatch_ms"] = dispatch_ms / double(state.iterations());
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetLabel(context().device_name());
}

void cpu_skinning(benchmark::State& state, kinema::SkinningMethod method) {
  Rig& r = const_cast<Rig&>(rig(std::size_t(state.range(0))));
  kinema::SkinJob job;
  job.method = method;
  job.skin = &r.skin;
  job.rest_positions = r.rest.data();
  job.rest_normals = r.rest_normals.data();
  job.palette = r.palette.data();
  job.palette_bones = kBones + 1;
  job.positions = r.positions.data();
  job.normals = r.normals.data();
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(r.positions.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("vertices")->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_CAPTURE(gpu_skinning, lbs, kinema::SkinningMethod::Lbs)->Name("gpu/lbs")->Apply(sizes);
BENCHMARK_CAPTURE(gpu_skinning, dqs, kinema::SkinningMethod::Dqs)->Name("gpu/dqs")->Apply(sizes);
BENCHMARK_CAPTURE(cpu_skinning, lbs, kinema::SkinningMethod::Lbs)->Name("cpu/lbs")->Apply(sizes);
BENCHMARK_CAPTURE(cpu_skinning, dqs, kinema::SkinningMethod::Dqs)->Name("cpu/dqs")->Apply(sizes);

}  // namespace

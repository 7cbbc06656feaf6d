// Morph targets and skinning per frame, as a face rig has them: 20,000
// vertices, 50 targets each moving a random tenth of the vertices (position
// and normal deltas), all 50 weights non-zero (the worst frame), 64 bones, 4
// influences per vertex, positions and normals out. Names read
//   cpu/skin            SkinJob alone, one thread, best SIMD path (the baseline)
//   cpu/morph           MorphJob alone (copy the rest mesh, add w·Δ)
//   cpu/morph_and_skin  MorphJob, then SkinJob on its output: a frame
//   gpu/skin            GpuSkinner without morphs: palette + dispatch + wait
//   gpu/morph_and_skin  the same with the 50 targets in the pass, weights uploaded each frame
// The GPU rows take whatever device Context picks (lavapipe here, whose times
// say nothing of a real GPU's). Results: docs/benchmarks.md (Morph targets).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/morph_job.h"
#include "kinema/runtime/skin_job.h"

namespace {

constexpr int kVertices = 20000, kTargets = 50, kBones = 64, kInfluences = 4;

struct FaceRig {
  kinema::Transforms T;
  kinema::CompactSkin skin;
  Eigen::MatrixXd V, N;
  std::vector<kinema::MorphSet> morphs;
  kinema::MorphWeights weights;
  kinema::CompactMorphs compact;
  std::vector<float> rest, rest_normals, palette, flat_weights, morphed, morphed_normals, positions, normals;

  FaceRig() {
    std::mt19937 random(20070101u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.05, 1.0);
    for (int i = 0; i < kBones; ++i) {
      Eigen::Affine3d M(Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized());
      M.pretranslate(Eigen::Vector3d(unit(random), unit(random), unit(random)));
      T.push_back(M);
    }
    kinema::bone_palette(T, palette);
    V.resize(kVertices, 3);
    N.resize(kVertices, 3);
    std::vector<std::vector<int>> bones(kVertices);
    std::vector<std::vector<double>> influence(kVertices);
    std::uniform_int_distribution<int> bone(0, kBones - 1);
    for (int j = 0; j < kVertices; ++j) {
      V.row(j) = Eigen::Vector3d(unit(random), unit(random), unit(random));
      N.row(j) = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
      while (bones[j].size() < std::size_t(kInfluences)) {
        const int b = bone(random);
        if (std::find(bones[j].begin(), bones[j].end(), b) != bones[j].end()) continue;
        bones[j].push_back(b);
        influence[j].push_back(positive(random));
      }
    }
    kinema::build_compact_skin(kinema::Skeleton(kBones), V, bones, influence, kInfluences, skin);
    kinema::MorphSet set;
    set.name = "face";
    set.vertex_count = kVertices;
    std::vector<int> order(kVertices);
    for (int j = 0; j < kVertices; ++j) order[j] = j;
    for (int t = 0; t < kTargets; ++t) {
      std::shuffle(order.begin(), order.end(), random);
      kinema::MorphTarget target;
      target.vertices.assign(order.begin(), order.begin() + kVertices / 10);
      std::sort(target.vertices.begin(), target.vertices.end());
      target.position_deltas = 0.05 * Eigen::MatrixXd::Random(target.vertices.size(), 3);
      target.normal_deltas = 0.05 * Eigen::MatrixXd::Random(target.vertices.size(), 3);
      set.targets.push_back(target);
      set.default_weights.push_back(positive(random));
    }
    morphs.push_back(set);
    weights = kinema::default_morph_weights(morphs);
    compact = kinema::build_compact_morphs(morphs, kVertices);
    flat_weights = kinema::flat_morph_weights(weights);
    for (int j = 0; j < kVertices; ++j)
      for (int c = 0; c < 3; ++c) rest.push_back(float(V(j, c))), rest_normals.push_back(float(N(j, c)));
    morphed.resize(rest.size());
    morphed_normals.resize(rest.size());
    positions.resize(rest.size());
    normals.resize(rest.size());
  }
};

FaceRig& rig() {
  static FaceRig face;
  return face;
}

kinema::MorphJob morph_job(FaceRig& r) {
  kinema::MorphJob job;
  job.morphs = &r.compact;
  job.weights = r.flat_weights.data();
  job.rest_positions = r.rest.data();
  job.rest_normals = r.rest_normals.data();
  job.vertex_count = kVertices;
  job.positions = r.morphed.data();
  job.normals = r.morphed_normals.data();
  return job;
}

kinema::SkinJob skin_job(FaceRig& r, const float* rest, const float* rest_normals) {
  kinema::SkinJob job;
  job.skin = &r.skin;
  job.rest_positions = rest;
  job.rest_normals = rest_normals;
  job.palette = r.palette.data();
  job.palette_bones = kBones + 1;
  job.positions = r.positions.data();
  job.normals = r.normals.data();
  return job;
}

void cpu_skin(benchmark::State& state) {
  FaceRig& r = rig();
  const kinema::SkinJob skin = skin_job(r, r.rest.data(), r.rest_normals.data());
  for (auto _ : state) {
    skin.Run();
    benchmark::ClobberMemory();
  }
  state.SetLabel(kinema::skin_simd_name(kinema::skin_simd_best()));
}

void cpu_morph(benchmark::State& state) {
  FaceRig& r = rig();
  const kinema::MorphJob morph = morph_job(r);
  for (auto _ : state) {
    morph.Run();
    benchmark::ClobberMemory();
  }
}

void cpu_morph_and_skin(benchmark::State& state) {
  FaceRig& r = rig();
  const kinema::MorphJob morph = morph_job(r);
  const kinema::SkinJob skin = skin_job(r, r.morphed.data(), r.morphed_normals.data());
  for (auto _ : state) {
    morph.Run();
    skin.Run();
    benchmark::ClobberMemory();
  }
  state.SetLabel(kinema::skin_simd_name(kinema::skin_simd_best()));
}

kinema::gpu::Context& context() {
  static kinema::gpu::Context context;
  return context;
}

void gpu_frames(benchmark::State& state, bool morphed) {
  FaceRig& r = rig();
  kinema::gpu::GpuSkinner skinner(context());
  skinner.upload(r.skin, r.V, r.N, kBones);
  if (morphed) skinner.upload_morphs(r.morphs);
  double dispatch_ms = 0.0;
  for (auto _ : state) {
    if (morphed) skinner.update_morph_weights(r.weights);
    skinner.skin(r.T);
    dispatch_ms += skinner.last_dispatch_ms();
  }
  state.counters["dispatch_ms"] = dispatch_ms / double(state.iterations());
  state.SetLabel(context().device_name());
}

}  // namespace

BENCHMARK(cpu_skin)->Name("cpu/skin")->Unit(benchmark::kMicrosecond);
BENCHMARK(cpu_morph)->Name("cpu/morph")->Unit(benchmark::kMicrosecond);
BENCHMARK(cpu_morph_and_skin)->Name("cpu/morph_and_skin")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gpu_frames, skin, false)->Name("gpu/skin")->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(gpu_frames, morph, true)->Name("gpu/morph_and_skin")->Unit(benchmark::kMicrosecond)->UseRealTime();

// Kinema's SkinJob side by side with ozz-animation's SIMD SkinningJob, the
// peer that issue #8 sets its CPU skinning targets against (≥ 1.5× on one
// thread, ≥ 1.43× on two).
//
// Built only when KINEMA_OZZ_DIR names an ozz-animation source tree (it is not
// a Debian package; bench/CMakeLists.txt compiles its skinning_job.cc with
// AVX2 and FMA, as ozz's own build does on this kind of CPU). Both jobs skin
// the same SyntheticRig (synthetic_rig.h: 1M vertices, 64 bones, 4
// influences) in the same process, run after run, alternating which goes
// first, so that both see the same moment of this shared, noisy machine:
// rates measured in separate processes a few seconds apart differed by up to
// 1.8× for the same code. Two threads: each job starts one std::thread per
// run for the second half of the vertices, as SkinJob does.
//
// Names read side_by_side/lbs/<positions|normals>/threads:<N>. Counters:
// kinema and ozz, M vertices/s from each one's median run; ratio, the median
// of the per-run ratios kinema/ozz. Results: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "kinema/runtime/skin_job.h"
#include "ozz/base/maths/simd_math.h"
#include "ozz/geometry/runtime/skinning_job.h"
#include "synthetic_rig.h"

#if !defined(OZZ_SIMD_AVX2) || !defined(OZZ_SIMD_FMA)
#error "ozz's SIMD configuration did not pick AVX2 and FMA (bench/CMakeLists.txt passes -mavx2 -mfma)"
#endif

namespace {

using kinema::bench::kBones;
using kinema::bench::kVertices;
constexpr int kInfluences = 4;

// The rig in ozz's layout: column-major 4×4 joint matrices, and the first
// influences − 1 weights per vertex (ozz derives the last as 1 − their sum).
struct OzzRig {
  kinema::bench::SyntheticRig rig{kInfluences, kInfluences};
  std::vector<ozz::math::Float4x4> matrices;
  std::vector<float> weights, positions, normals;

  OzzRig() {
    for (const Eigen::Affine3d& T : rig.T) {
      const Eigen::Matrix4d m = T.matrix();
      ozz::math::Float4x4 matrix;
      for (int c = 0; c < 4; ++c)
        matrix.cols[c] = ozz::math::simd_float4::Load(static_cast<float>(m(0, c)), static_cast<float>(m(1, c)),
                                                      static_cast<float>(m(2, c)), static_cast<float>(m(3, c)));
      matrices.push_back(matrix);
    }
    for (std::size_t j = 0; j < kVertices; ++j)
      for (int k = 0; k < kInfluences - 1; ++k) weights.push_back(rig.skin.weights[j * kInfluences + k]);
    positions.resize(rig.rest.size());
    normals.resize(rig.rest.size());
  }

  // ozz's job for vertices [begin, end).
  ozz::geometry::SkinningJob job(std::size_t begin, std::size_t end, bool with_normals) {
    const std::size_t n = end - begin;
    ozz::geometry::SkinningJob job;
    job.vertex_count = static_cast<int>(n);
    job.influences_count = kInfluences;
    job.joint_matrices = {matrices.data(), matrices.size()};
    job.joint_indices = {rig.skin.bones().data() + begin * kInfluences, n * kInfluences};
    job.joint_indices_stride = sizeof(std::uint16_t) * kInfluences;
    job.joint_weights = {weights.data() + begin * (kInfluences - 1), n * (kInfluences - 1)};
    job.joint_weights_stride = sizeof(float) * (kInfluences - 1);
    job.in_positions = {rig.rest.data() + begin * 3, n * 3};
    job.in_positions_stride = sizeof(float) * 3;
    job.out_positions = {positions.data() + begin * 3, n * 3};
    job.out_positions_stride = sizeof(float) * 3;
    if (with_normals) {
      job.in_normals = {rig.rest_normals.data() + begin * 3, n * 3};
      job.in_normals_stride = sizeof(float) * 3;
      job.out_normals = {normals.data() + begin * 3, n * 3};
      job.out_normals_stride = sizeof(float) * 3;
    }
    return job;
  }
};

OzzRig& ozz_rig() {
  static OzzRig instance;
  return instance;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void side_by_side(benchmark::State& state, bool with_normals, int threads) {
  OzzRig& r = ozz_rig();
  kinema::SkinJob kinema_job;
  kinema_job.skin = &r.rig.skin;
  kinema_job.rest_positions = r.rig.rest.data();
  kinema_job.rest_normals = with_normals ? r.rig.rest_normals.data() : nullptr;
  kinema_job.palette = r.rig.palette.data();
  kinema_job.palette_bones = r.rig.palette.size() / 12;
  kinema_job.threads = threads;
  kinema_job.positions = r.rig.positions.data();
  kinema_job.normals = with_normals ? r.rig.normals.data() : nullptr;
  // SkinJob's split for two threads: half the vertices, rounded up to 16.
  const std::size_t half = (kVertices / 2 + 15) / 16 * 16;
  const ozz::geometry::SkinningJob whole = r.job(0, kVertices, with_normals);
  const ozz::geometry::SkinningJob first = r.job(0, half, with_normals);
  const ozz::geometry::SkinningJob second = r.job(half, kVertices, with_normals);
  if (!whole.Validate() || !first.Validate() || !second.Validate()) {
    state.SkipWithError("ozz's SkinningJob rejects the rig");
    return;
  }
  auto run_ozz = [&] {
    if (threads == 1) return whole.Run();
    bool second_ran = false;
    std::thread worker([&] { second_ran = second.Run(); });
    const bool first_ran = first.Run();
    worker.join();
    return first_ran && second_ran;
  };
  auto seconds = [](auto&& run) {
    const auto start = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> kinema_times, ozz_times, ratios;
  bool ozz_ran = true;
  for (auto _ : state) {
    double kinema_time, ozz_time;
    if (ratios.size() % 2 == 0) {
      ozz_time = seconds([&] { ozz_ran = run_ozz() && ozz_ran; });
      kinema_time = seconds([&] { kinema_job.Run(); });
    } else {
      kinema_time = seconds([&] { kinema_job.Run(); });
      ozz_time = seconds([&] { ozz_ran = run_ozz() && ozz_ran; });
    }
    state.SetIterationTime(kinema_time + ozz_time);
    kinema_times.push_back(kinema_time), ozz_times.push_back(ozz_time), ratios.push_back(ozz_time / kinema_time);
    benchmark::DoNotOptimize(r.positions.data());
    benchmark::DoNotOptimize(r.rig.positions.data());
    benchmark::ClobberMemory();
  }
  if (!ozz_ran) {
    state.SkipWithError("ozz's SkinningJob::Run failed");
    return;
  }
  state.counters["kinema"] = kVertices / median(kinema_times) / 1e6;
  state.counters["ozz"] = kVertices / median(ozz_times) / 1e6;
  state.counters["ratio"] = median(ratios);
}

const bool registered = [] {
  for (int threads : {1, 2})
    for (bool with_normals : {false, true})
      benchmark::RegisterBenchmark(("side_by_side/lbs/" + std::string(with_normals ? "normals" : "positions") +
                                    "/threads:" + std::to_string(threads)).c_str(),
                                   side_by_side, with_normals, threads)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->Iterations(200);
  return true;
}();

}  // namespace

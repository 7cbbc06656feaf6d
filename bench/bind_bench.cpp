// kinema bind's bone heat (bone_heat_job.h): the course lamp (12,440 vertices,
// 5 bones; the target is 1 s) and a 50,002-vertex tube with a chain of
// 60 bones (target 5 s). Blender 3.4's "With Automatic Weights" is the peer:
// scripts/blender_automatic_weights.py times it (docs/rigging.md).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "../tests/tube_rig.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/rigging/bone_heat_job.h"

namespace {

void run_bone_heat(benchmark::State& state, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                   const kinema::Skeleton& skeleton) {
  for (auto _ : state) {
    kinema::BoneHeatJob job;
    job.V = &V;
    job.F = &F;
    job.skeleton = &skeleton;
    job.Run();
    benchmark::DoNotOptimize(job.W.data());
  }
  state.counters["vertices"] = static_cast<double>(V.rows());
  state.counters["bones"] = static_cast<double>(skeleton.size());
}

void BM_BoneHeatCourseLamp(benchmark::State& state) {
  const std::string path = KINEMA_SHARED_ASSETS "/course/ikea-lamp.json";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("the course lamp is missing (../shared/assets)");
    return;
  }
  const kinema::Model rig = kinema::load_course_rig(path);
  run_bone_heat(state, rig.V, rig.F, rig.skeleton);
}
BENCHMARK(BM_BoneHeatCourseLamp)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BoneHeatTube50kVertices60Bones(benchmark::State& state) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  kinema::Skeleton skeleton;
  kinema_test::tube_rig(6.0, 1.0, 200, 250, 60, V, F, skeleton);
  run_bone_heat(state, V, F, skeleton);
}
BENCHMARK(BM_BoneHeatTube50kVertices60Bones)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

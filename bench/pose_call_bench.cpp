// What one pose costs in C++, called as the Python module's Rig.pose calls it:
// the clip's pose at a time (model_pose_at) and the double-precision skinned
// mesh (posed_mesh), for a rig file. bench/python_pose_bench.py runs this
// program and the same calls from Python and reports the ratio (docs/python.md).
//
//   KINEMA_POSE_BENCH_RIG  the rig (default: the shared Fox)
//   cpu/pose               64 times over the first clip, one call per iteration
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "kinema/document/opened_file.h"

namespace {

std::string rig_path() {
  const char* path = std::getenv("KINEMA_POSE_BENCH_RIG");
  return path ? path : std::string(KINEMA_SHARED_ASSETS) + "/gltf/Fox/Fox.glb";
}

// The times Python cycles through too: 64 evenly over the first clip.
double time_at(const kinema::Model& model, int i) {
  const double end = model.clips.empty() ? 0.0 : model.clips[0].end();
  return end * (i % 64) / 63.0;
}

void BM_Pose(benchmark::State& state) {
  const kinema::Model model = kinema::open_rig_or_document(rig_path()).model;
  int i = 0;
  for (auto _ : state) {
    Eigen::MatrixXd U;  // a new mesh per call, as Python gets one
    const kinema::ModelPose pose = kinema::model_pose_at(model, model.clips.empty() ? -1 : 0, time_at(model, i++));
    kinema::posed_mesh(model, pose, kinema::SkinningMethod::Lbs, U);
    benchmark::DoNotOptimize(U.data());
  }
  state.counters["vertices"] = double(model.V.rows());
}
BENCHMARK(BM_Pose)->Name("cpu/pose")->Unit(benchmark::kMicrosecond);

}  // namespace

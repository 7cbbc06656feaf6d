// Opening an FBX character and showing its first pose (issue 17's "a
// 100k-vertex FBX character opens and shows its first pose in ≤ 1 s"):
//   import/fbx/fox_dense  load_model (Assimp in its child process, the glTF
//                         conversion, the glTF reader) and posed_mesh of the
//                         first clip at 0 s, on the Fox subdivided 4 times by
//                         Blender (124,992 vertices in Blender; 442,353 once
//                         each face corner that differs is its own vertex)
// The file is made by hand, from third-party data, so it is not committed:
//   blender -b --python scripts/blender/dense_fbx.py -- ../shared/assets/gltf/Fox/Fox.glb build/fbx-check/Fox-dense.fbx 4
// KINEMA_BENCH_FBX names another file. Results: docs/benchmarks.md (import).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "kinema/document/opened_file.h"
#include "kinema/offline/load_model.h"

namespace {

std::string fbx_path() {
  const char* given = std::getenv("KINEMA_BENCH_FBX");
  return given ? given : std::string(KINEMA_SOURCE_DIR) + "/build/fbx-check/Fox-dense.fbx";
}

void open_and_pose_fbx(benchmark::State& state) {
  const std::string path = fbx_path();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path + " (see bench/import_bench.cpp)").c_str());
    return;
  }
  std::size_t vertices = 0;
  for (auto _ : state) {
    const kinema::Model model = kinema::load_model(path);
    Eigen::MatrixXd U;
    kinema::posed_mesh(model, kinema::model_pose_at(model, model.clips.empty() ? -1 : 0, 0.0), kinema::SkinningMethod::Lbs,
                       U, nullptr);
    benchmark::DoNotOptimize(U.data());
    vertices = static_cast<std::size_t>(U.rows());
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(open_and_pose_fbx)->Name("import/fbx/fox_dense")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// Motion path sampling (kinema/document/motion_paths.h): a 10-second clip at
// the timeline's 30 frames per second (301 frames) for 20 bones, the issue's
// budget being under 1 ms of CPU. Names read
//   paths/synthetic/rig:<R>/bones:<B>  a tree of R bones (arms of 20), every
//                               bone keyed every half second (Catmull-Rom),
//                               paths for the B bones of the last arm
//   paths/fox/bones:20          the glTF Fox (../shared/assets), its first
//                               clip's motion stretched to 10 s, 20 bones;
//                               skipped without the asset
// Results: docs/benchmarks.md (Motion paths).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <numeric>
#include <random>

#include "kinema/document/motion_paths.h"
#include "kinema/offline/load_model.h"

namespace {

using namespace kinema;

std::shared_ptr<const Model> tree_rig(int arms) {
  auto model = std::make_shared<Model>();
  model->path = "tree.json";
  model->format = "course";
  for (int arm = 0; arm < arms; ++arm)
    for (int i = 0; i < 20; ++i) {
      Bone bone;
      bone.name = "arm" + std::to_string(arm) + "." + std::to_string(i);
      bone.parent = i == 0 ? -1 : int(model->skeleton.size()) - 1;
      bone.weight_index = int(model->skeleton.size());
      bone.length = 0.1;
      bone.rest_T = Eigen::Translation3d(0.1 * i, 0.2 * arm, 0) * Eigen::Affine3d::Identity();
      model->skeleton.push_back(bone);
    }
  return model;
}

Document keyed_document(std::shared_ptr<const Model> rig, double length) {
  Document doc = make_document(std::move(rig));
  doc.state.clip().length = length;
  doc.state.clip().tracks.clear();
  std::mt19937 random(11u);
  std::uniform_real_distribution<double> angle(-40, 40);
  for (int b = 0; b < int(doc.state.skeleton.size()); ++b) {
    Track track;
    track.bone = b;
    for (double t = 0; t <= length + 1e-9; t += 0.5) track.keys.push_back({t, Eigen::Vector3d(angle(random), angle(random), angle(random))});
    doc.state.clip().tracks.push_back(track);
  }
  return doc;
}

void run(benchmark::State& state, const Document& doc, const std::vector<int>& bones) {
  std::vector<MotionPath> paths;
  for (auto _ : state) {
    motion_paths(doc, bones, 30.0, paths);
    benchmark::DoNotOptimize(paths.data());
  }
  state.counters["points"] = double(paths.size() * paths.front().points.size());
}

void BM_Synthetic(benchmark::State& state) {
  const Document doc = keyed_document(tree_rig(int(state.range(0)) / 20), 10.0);
  std::vector<int> bones(state.range(1));
  std::iota(bones.begin(), bones.end(), int(state.range(0) - state.range(1)));
  run(state, doc, bones);
}
BENCHMARK(BM_Synthetic)
    ->Name("paths/synthetic")
    ->ArgNames({"rig", "bones"})
    ->Args({20, 1})
    ->Args({20, 20})
    ->Args({60, 20})
    ->Unit(benchmark::kMicrosecond);

void BM_Fox(benchmark::State& state) {
  const std::string path = std::string(KINEMA_SHARED_ASSETS) + "/gltf/Fox/Fox.glb";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("no Fox in the shared assets");
    return;
  }
  static const Document doc = [&] {
    Document d = make_document(std::make_shared<const Model>(load_model(path)));
    d.state.clip().length = 10.0;  // the source's motion holds its last pose after its own end
    return d;
  }();
  std::vector<int> bones(std::min<std::size_t>(20, doc.state.skeleton.size()));
  std::iota(bones.begin(), bones.end(), int(doc.state.skeleton.size() - bones.size()));
  run(state, doc, bones);
}
BENCHMARK(BM_Fox)->Name("paths/fox/bones:20")->Unit(benchmark::kMicrosecond);

}  // namespace

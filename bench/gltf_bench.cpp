// glTF playback and loading cost on the Fox sample (24 bones, 26 nodes,
// 3 LINEAR clips; ../shared/assets/gltf/Fox/Fox.glb).
//   gltf/sample/fox_survey  sample_transform_animation at a new time each
//                           iteration (60 Hz steps through the 3.4 s clip)
//   gltf/fk/fox_rest        the baseline: forward_kinematics of the same
//                           24-bone skeleton from xzx angles (the course path)
//   gltf/load/fox           load_gltf of the whole file (parse, validate, skin)
// Results: docs/benchmarks.md (glTF).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/forward_kinematics.h"

namespace {

const std::string kFox = std::string(KINEMA_SHARED_ASSETS) + "/gltf/Fox/Fox.glb";

bool have_fox(benchmark::State& state) {
  if (std::filesystem::exists(kFox)) return true;
  state.SkipWithError(("missing " + kFox).c_str());
  return false;
}

void sample_fox_survey(benchmark::State& state) {
  if (!have_fox(state)) return;
  const kinema::Model model = kinema::load_gltf(kFox);
  const kinema::TransformAnimation& animation = *model.clips[0].transforms;
  kinema::Transforms T;
  double t = 0.0;
  for (auto _ : state) {
    kinema::sample_transform_animation(animation, t, T);
    benchmark::DoNotOptimize(T.data());
    t = std::fmod(t + 1.0 / 60.0, animation.end);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(sample_fox_survey)->Name("gltf/sample/fox_survey");

void fk_fox_rest(benchmark::State& state) {
  if (!have_fox(state)) return;
  kinema::Skeleton skeleton = kinema::load_gltf(kFox).skeleton;
  for (kinema::Bone& bone : skeleton) bone.xzx = Eigen::Vector3d(10, 20, 30);
  kinema::Transforms T;
  for (auto _ : state) {
    kinema::forward_kinematics(skeleton, T);
    benchmark::DoNotOptimize(T.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(fk_fox_rest)->Name("gltf/fk/fox_rest");

void load_fox(benchmark::State& state) {
  if (!have_fox(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(kinema::load_gltf(kFox).V.data());
}
BENCHMARK(load_fox)->Name("gltf/load/fox")->Unit(benchmark::kMillisecond);

// The baseline of the lazy load: what a command that draws pays, the load and
// then its texture's pixels (Texture::rgba decodes on first use).
void load_fox_and_decode(benchmark::State& state) {
  if (!have_fox(state)) return;
  for (auto _ : state) {
    const kinema::Model model = kinema::load_gltf(kFox);
    for (const kinema::Texture& texture : model.textures) benchmark::DoNotOptimize(texture.rgba().data());
  }
}
BENCHMARK(load_fox_and_decode)->Name("gltf/load/fox_and_decode")->Unit(benchmark::kMillisecond);

}  // namespace

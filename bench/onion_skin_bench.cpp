// The cost of onion skins per frame: the Fox (../shared/assets, 1728 vertices)
// skinned and drawn offscreen at 640×400 with 0, 2, 4, 8 or 16 ghosts, each
// ghost one more skinning dispatch and one more draw, as the editor does it
// (onion_ghosts, ghost_poses, GpuSkinner per ghost, SceneRenderer ghosts).
// Names read
//   frame/ghosts:<G>   wall clock of one frame: ghost times and poses on the
//                      CPU, palettes, the dispatches, the render pass, submit
//                      and wait; counter skinning_ms: all dispatches from GPU
//                      timestamps (where the device has them)
// On lavapipe (CI, this VM) this measures that the path works and how the
// cost grows with ghosts, not what a real GPU takes. Results: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "kinema/document/onion_skins.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/offscreen_target.h"
#include "kinema/gpu/scene_renderer.h"
#include "kinema/offline/load_model.h"

namespace {

using namespace kinema;
using namespace kinema::gpu;

void BM_Frame(benchmark::State& state) {
  const std::string path = std::string(KINEMA_SHARED_ASSETS) + "/gltf/Fox/Fox.glb";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("no Fox in the shared assets");
    return;
  }
  Document doc = make_document(std::make_shared<const Model>(load_model(path)));
  doc.time = 0.5 * timeline_length(doc);
  const int ghost_count = int(state.range(0));
  doc.display.onion = {ghost_count > 0, std::max(1, ghost_count / 2), 2, false, 0.35};
  const Model& rig = *doc.rig;
  Context context;
  OffscreenTarget target(context, 640, 400);
  SceneRenderer scene(context, target.render_pass(), 0);
  GpuSkinner mesh(context);
  mesh.upload(rig.skin, rig.V, rig.N, rig.skeleton.size());
  scene.set_mesh(mesh, rig.F, rig.skin);
  std::vector<std::unique_ptr<GpuSkinner>> ghosts;
  for (int g = 0; g < ghost_count; ++g) {
    ghosts.push_back(std::make_unique<GpuSkinner>(context));
    ghosts.back()->upload(rig.skin, rig.V, rig.N, rig.skeleton.size());
  }
  SceneView view;
  const Eigen::Vector3d lo = rig.V.colwise().minCoeff(), hi = rig.V.colwise().maxCoeff();
  view.camera = frame_bounding_box(glm::vec3(lo.x(), lo.y(), lo.z()), glm::vec3(hi.x(), hi.y(), hi.z()), Orbit{}, 1.6f);
  Skeleton skeleton;
  Transforms T;
  std::vector<OnionGhost> times;
  std::vector<Transforms> poses;
  std::vector<MorphWeights> morphs;
  double skinning_ms = 0;
  for (auto _ : state) {
    shown_pose(doc, skeleton, T);
    times.clear();
    if (doc.display.onion.on) onion_ghosts(doc, 30.0, times);
    ghost_poses(doc, times, poses, morphs);
    mesh.update_palette(T);
    view.ghosts.clear();
    for (std::size_t g = 0; g < times.size(); ++g) {
      ghosts[g]->update_palette(poses[g]);
      view.ghosts.push_back({ghosts[g].get(), glm::vec4(1, 0.5f, 0.3f, 0.35f)});
    }
    scene.prepare(0, view);
    context.submit_and_wait([&](VkCommandBuffer cmd) {
      mesh.record_dispatch(cmd);
      for (std::size_t g = 0; g < times.size(); ++g) ghosts[g]->record_dispatch(cmd);
      target.begin(cmd, glm::vec4(0, 0, 0, 1));
      scene.record(cmd, 0, target.extent());
      target.end(cmd);
    });
    skinning_ms = mesh.last_dispatch_ms();
    for (std::size_t g = 0; g < times.size(); ++g) skinning_ms += ghosts[g]->last_dispatch_ms();
  }
  if (int(times.size()) != ghost_count) state.SkipWithError("the clip is too short for the ghosts asked for");
  state.counters["skinning_ms"] = skinning_ms;
}
BENCHMARK(BM_Frame)->Name("frame")->ArgName("ghosts")->Arg(0)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

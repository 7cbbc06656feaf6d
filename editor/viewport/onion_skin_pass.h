#pragma once
// The onion skins on the GPU: one GpuSkinner per ghost, each with its own
// bone palette and skinned vertex buffers, so that each ghost costs one
// skinning dispatch and one draw (SceneRenderer draws them). A ghost's
// skinner holds its own copy of the rest mesh; that keeps GpuSkinner as it
// is, at #V·(6 floats + the influences) per ghost (the Fox: about 150 kB).
//
// Per frame, after Session::forward():
//   prepare(s, view)  palettes of s.ghosts (skinners made on first need) and
//                     view.ghosts with their tints; host writes only, so the
//                     previous frame's work must have completed
//   record(cmd)       the ghosts' dispatches, before the render pass
#include <vulkan/vulkan.h>

#include <memory>
#include <vector>

#include "editor/session/session.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/scene_renderer.h"

namespace kinema::editor {

class OnionSkinPass {
 public:
  explicit OnionSkinPass(const gpu::Context& context) : context_(context) {}

  // A new rig (or none, for a rig without a skinned mesh): the old skinners go.
  // The device must be idle.
  void set_mesh(std::shared_ptr<const Model> rig);
  // The skin the ghosts pose with, the mesh's (Session::skin: the rig's or
  // the painted weights', built for `bones` bones), which must outlive its
  // use: ghosts made already take it at once, new ones when made. The device
  // must be idle.
  void set_skin(const CompactSkin& skin, std::size_t bones);
  void prepare(const Session& s, gpu::SceneView& view);
  void record(VkCommandBuffer cmd);
  // GPU time of the last completed frame's ghost dispatches, summed; -1 when it had none.
  double last_dispatch_ms() const;

 private:
  void upload_mesh(gpu::GpuSkinner& skinner) const;  // the rest mesh, skin_ and the morph targets

  const gpu::Context& context_;
  std::shared_ptr<const Model> rig_;
  const CompactSkin* skin_ = nullptr;  // rig_->skin until set_skin
  std::size_t skin_bones_ = 0;
  std::vector<std::unique_ptr<gpu::GpuSkinner>> skinners_;
  std::vector<Transforms> poses_;
  Transforms skin_pose_;  // a ghost's pose as the skin reads it (pose_for_skin)
  std::vector<MorphWeights> morphs_;
  std::size_t recorded_ = 0, prepared_ = 0;
};

// A ghost's tint: warm before the playhead, cool after, its alpha the
// opacity, fading with distance (the nearest at full opacity).
glm::vec4 ghost_colour(const OnionSkins& settings, const OnionGhost& ghost);

}  // namespace kinema::editor

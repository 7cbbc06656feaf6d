#pragma once
// Headless pictures of a posed model: GpuSkinner + SceneRenderer + OffscreenTarget
// wired together, as `kinema render` and the tests use them.
//
// Inputs:
//   model          a loaded rig (mesh, skin, skeleton); must outlive the renderer
//   width, height  image size in pixels
//   posed, T       the pose: skeleton with its angles, #bones pose transforms;
//                  a model's morph targets take the weights last given to
//                  skinner().update_morph_weights() (their defaults at first)
//   options        skinning method, camera orbit and the box it frames, toggles
// Outputs:
//   render()       an RGBA image; skinned_box() the box of the skinned vertices
#include <glm/glm.hpp>

#include "kinema/gpu/camera.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/offscreen_target.h"
#include "kinema/gpu/scene_renderer.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/skin_job.h"

namespace kinema::gpu {

struct Box {
  glm::vec3 min{0.0f}, max{0.0f};
  void extend(const Box& other) {
    min = glm::min(min, other.min);
    max = glm::max(max, other.max);
  }
};

struct RenderOptions {
  SkinningMethod method = SkinningMethod::Lbs;
  Orbit orbit;
  Box framed;  // the camera frames this box; the grid lies under it
  bool show_mesh = true, show_bones = true, show_grid = true;
  bool weight_colours = false, wireframe = false;
  bool materials = true;  // base colours and textures where the model has materials (else clay)
  int selected_bone = -1;
  glm::vec4 background{0.12f, 0.13f, 0.16f, 1.0f};
};

class ModelRenderer {
 public:
  ModelRenderer(const Context& context, const Model& model, std::uint32_t width, std::uint32_t height);

  // Skins the pose on the GPU and returns the box of the vertices and bone tips.
  Box skinned_box(const Skeleton& posed, const Transforms& T, SkinningMethod method);
  Image render(const Skeleton& posed, const Transforms& T, const RenderOptions& options);
  // The camera render() uses for these options (for checking projections).
  Camera camera(const RenderOptions& options) const;

  GpuSkinner& skinner() { return skinner_; }

 private:
  const Context& context_;
  const Model& model_;
  GpuSkinner skinner_;
  OffscreenTarget target_;
  SceneRenderer scene_;
};

}  // namespace kinema::gpu

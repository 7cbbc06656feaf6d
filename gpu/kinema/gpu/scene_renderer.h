#pragma once
// Draws a Kinema scene into a render pass the caller owns: the skinned mesh
// (straight from GpuSkinner's output buffers, lit by its normals, in its
// materials' base colours and textures, or in clay grey, or coloured by
// weights, or drawn as a wireframe), the skeleton as the course's
// pointed bones (octahedra from tail to tip, coloured by depth in the tree, the
// selected one highlighted), a ground grid, and the caller's line and marker
// overlays (IK targets, limit arcs). The editor draws it into its swapchain
// pass; OffscreenTarget is the headless user.
//
// Per frame:
//   prepare(frame, view)           host writes only (bones, grid, overlays) into
//                                  frame slot `frame` < frames_in_flight, whose
//                                  previous submission must have completed
//   record(cmd, frame, extent)     inside the caller's render pass (subpass
//                                  `subpass`): sets viewport and scissor, draws
// The render pass must have one colour attachment and a depth attachment.
// Drawing order: mesh and grid, then the ghosts (onion skins: other skinners'
// outputs of the same mesh, lit in one tint each, alpha-blended, depth-tested
// against the mesh without writing depth, in the order given), then the depth
// attachment is cleared and the bones, markers and overlay lines are drawn
// over them (an X-ray skeleton, as rig editors show it), still depth-tested
// among themselves.
#include <vulkan/vulkan.h>

#include <Eigen/Core>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "kinema/gpu/buffer.h"
#include "kinema/gpu/camera.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/texture.h"
#include "kinema/runtime/bone.h"
#include "kinema/runtime/material.h"

namespace kinema::gpu {

struct LineSegment {
  glm::vec3 a{0.0f}, b{0.0f};
  glm::vec4 colour{1.0f};
};

// A small solid octahedron at a world position: IK targets, picked points.
struct Marker {
  glm::vec3 position{0.0f};
  float radius = 0.01f;
  glm::vec4 colour{1.0f};
};

// A ghost of the mesh: a skinner holding the same mesh as set_mesh's (its
// own palette and outputs, dispatched by the caller before the pass), drawn
// in one colour whose alpha is its opacity.
struct Ghost {
  const GpuSkinner* skinner = nullptr;
  glm::vec4 colour{1.0f};
};

struct SceneView {
  Camera camera;
  bool show_mesh = true;
  bool show_bones = true;
  bool show_grid = true;
  bool weight_colours = false;  // each bone a colour, blended by the vertex's weights
  // The materials' base colours (factor × texture, lit in linear light) where
  // set_materials gave some; off, or without materials: the clay grey.
  // Weight colours and wireframe take precedence.
  bool materials = true;
  bool wireframe = false;       // the mesh's edges instead of its shaded surface
  int selected_bone = -1;       // highlighted; -1 for none
  // Bones are drawn when both are set: tail T_i·rest_T_i·0, tip T_i·rest_T_i·(length,0,0).
  const Skeleton* skeleton = nullptr;
  const Transforms* T = nullptr;
  // The grid lies at box_min.y, spans the box's footprint with a margin.
  glm::vec3 box_min{-1.0f}, box_max{1.0f};
  std::vector<LineSegment> lines;
  std::vector<Marker> markers;
  std::vector<Ghost> ghosts;  // each skinner's vertex count must be set_mesh's
};

// The colour bone i gets in weight colouring (distinct hues, golden-ratio spaced).
glm::vec3 bone_colour(int bone);

class SceneRenderer {
 public:
  SceneRenderer(const Context& context, VkRenderPass render_pass, std::uint32_t subpass,
                VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT, std::uint32_t frames_in_flight = 1);
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // The mesh to draw from now on: the skinner's outputs, with triangles F
  // (#F×3, indices < #V) and the influences for weight colouring. The skinner
  // must outlive the renderer or the next set_mesh.
  void set_mesh(const GpuSkinner& skinner, const Eigen::MatrixXi& F, const CompactSkin& skin);
  // The mesh's materials (after set_mesh, which forgets them): face f is drawn
  // with materials[face_material[f]] (-1: clay grey), textures sampled at UV.
  // face_material is #F or empty (no materials); UV is #V×2, or empty when no
  // material has a texture. Throws kinema::Error for sizes or indices that do
  // not match, and whatever GpuTexture refuses.
  void set_materials(const Eigen::MatrixXd& UV, const std::vector<int>& face_material,
                     const std::vector<Material>& materials, const std::vector<Texture>& textures);
  void prepare(std::uint32_t frame, const SceneView& view);
  void record(VkCommandBuffer cmd, std::uint32_t frame, VkExtent2D extent) const;

  // True when wireframe uses polygon mode LINE (fillModeNonSolid); false when it
  // draws the triangles' edges as a line list.
  bool wireframe_by_polygon_mode() const { return polygon_mode_line_; }

 private:
  const Context& context_;
  bool polygon_mode_line_ = false;
  PipelineLayout layout_;
  DescriptorSetLayout texture_set_layout_;  // one combined image sampler
  PipelineLayout textured_layout_;
  ShaderModule lit_vert_, lit_frag_, textured_vert_, textured_frag_, line_vert_, line_frag_;
  Pipeline lit_, textured_, lines_, wire_, ghost_;
  const GpuSkinner* skinner_ = nullptr;
  std::uint32_t mesh_index_count_ = 0, edge_index_count_ = 0;
  Buffer triangle_indices_, edge_indices_, plain_colours_, weight_colours_, wire_colours_;
  // Materials: per-vertex base colour factors and UVs, one texture (and its
  // descriptor set) per model texture plus a white one for untextured faces,
  // and the runs of triangles that share a texture.
  std::vector<std::uint32_t> triangles_;  // the index buffer's contents, F in order
  Buffer base_colours_, uvs_;
  std::vector<std::unique_ptr<GpuTexture>> textures_;
  DescriptorPool descriptor_pool_;
  std::vector<VkDescriptorSet> texture_sets_;  // freed with the pool
  struct DrawRange {
    std::uint32_t first_index = 0, index_count = 0, set = 0;
  };
  std::vector<DrawRange> material_ranges_;  // empty: no materials, draw clay
  struct Frame {
    Camera camera;
    bool show_mesh = false, weight_colours = false, wireframe = false, materials = false;
    Buffer solids;  // triangles of bones and markers: all positions, then normals, then colours
    std::uint32_t solid_vertices = 0;
    Buffer lines;   // grid then overlay segments: all positions, then colours
    std::uint32_t grid_vertices = 0, line_vertices = 0;
    std::vector<VkBuffer> ghost_positions, ghost_normals;
    Buffer ghost_colours;  // one colour per ghost, read per instance
  };
  std::vector<Frame> frames_;
};

}  // namespace kinema::gpu

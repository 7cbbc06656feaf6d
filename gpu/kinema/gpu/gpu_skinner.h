#pragma once
// Compute-shader skinning (shaders/skin.comp) of a model's rest mesh, linear
// blend (LBS) or dual quaternion (DQS), matching skin_reference() in
// kinema/runtime/skin_job.h.
//
// Morph targets (morph_targets.h) are applied in the same pass, before the
// skin, from a per-vertex list of (target, Δp, Δn): each invocation adds
// w·Δ for its own vertex's entries, so the cost is the non-zero deltas'.
//
// Use: upload(skin, V, N) once (and upload_morphs(sets) for a morphed mesh,
// update_morph_weights(w) when the weights change); then per frame update_palette(T),
// record_dispatch(cmd) (or skin(T), which does both and waits), and draw
// straight from positions_buffer() / normals_buffer() (vertex buffers of
// #V·3 floats, tightly packed) or read_back() to the CPU.
//
// Inputs:
//   skin      #V compact influences (a stride of 1..32 per vertex), bone indices ≤ #bones
//   V, N      #V×3 rest positions and unit normals
//   T         #bones pose transforms, the same #bones as at upload
// Outputs:
//   positions, normals  #V·3 floats, pose space; normals unit length
//
// record_dispatch() ends with a barrier that makes the outputs visible to
// vertex input and to transfer reads, so the caller can draw right after it in
// the same command buffer. Timestamps around the dispatch give
// last_dispatch_ms() once the command buffer has completed.
#include <vulkan/vulkan.h>

#include <Eigen/Core>
#include <vector>

#include "kinema/gpu/buffer.h"
#include "kinema/gpu/context.h"
#include "kinema/runtime/bone.h"
#include "kinema/runtime/compact_skin.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/morph_targets.h"
#include "kinema/runtime/skin_job.h"

namespace kinema::gpu {

// Checks that a skin can be skinned on a device with these limits. Rejects,
// with a kinema::Error("gpu skinning", place, problem):
//   - zero vertices, or V and N with different row counts or not 3 columns
//   - skin.influences not a compact stride (1..8, 12, 16, 24, 32), or a skin whose slot count
//     is not #V·influences
//   - a bone index > bone_count (bone_count itself is the identity entry)
//   - a palette ((bone_count + 1)·48 bytes) or a per-vertex buffer larger than
//     maxStorageBufferRange
//   - more vertices than maxComputeWorkGroupCount[0]·[1] workgroups can cover
void validate_gpu_skin(const CompactSkin& skin, const Eigen::MatrixXd& V, const Eigen::MatrixXd& N,
                       std::size_t bone_count, const VkPhysicalDeviceLimits& limits);

// Checks morph sets against a mesh of vertex_count vertices (validate_morphs)
// and the device: per-vertex lists or weights larger than maxStorageBufferRange,
// or more than 2^32 - 1 entries or targets, are rejected.
void validate_gpu_morphs(const std::vector<MorphSet>& sets, std::size_t vertex_count,
                         const VkPhysicalDeviceLimits& limits);

class GpuSkinner {
 public:
  explicit GpuSkinner(const Context& context);
  GpuSkinner(const GpuSkinner&) = delete;
  GpuSkinner& operator=(const GpuSkinner&) = delete;

  // Uploads the rest mesh and influences; bone_count = #bones of the skeleton.
  void upload(const CompactSkin& skin, const Eigen::MatrixXd& V, const Eigen::MatrixXd& N,
              std::size_t bone_count);
  // upload() of a model's rest mesh and skin, and upload_morphs() of its morph targets if any.
  void upload_model(const Model& model);
  // Uploads the morph targets of the mesh given to upload() (which clears
  // them), with their default weights.
  void upload_morphs(const std::vector<MorphSet>& sets);
  // The morph weights the next dispatches use: one list per set of upload_morphs, one weight per target.
  void update_morph_weights(const MorphWeights& weights);
  // Writes this frame's palette (and its dual quaternions); T.size() must be bone_count.
  void update_palette(const Transforms& T);
  void set_method(SkinningMethod method) { method_ = method; }
  SkinningMethod method() const { return method_; }

  // Records the dispatch and the compute -> vertex input / transfer barrier.
  void record_dispatch(VkCommandBuffer cmd);
  // update_palette + record_dispatch in a one-time command buffer, waited for.
  void skin(const Transforms& T);
  // Copies the outputs to the CPU (#V·3 floats each); call after the work completed.
  void read_back(std::vector<float>& positions, std::vector<float>& normals) const;

  VkBuffer positions_buffer() const { return out_positions_.get(); }
  VkBuffer normals_buffer() const { return out_normals_.get(); }
  std::size_t vertex_count() const { return vertex_count_; }
  std::size_t bone_count() const { return bone_count_; }
  // GPU time of the last completed dispatch, from timestamps; negative when unavailable.
  double last_dispatch_ms() const;

 private:
  const Context& context_;
  SkinningMethod method_ = SkinningMethod::Lbs;
  std::size_t vertex_count_ = 0, bone_count_ = 0;
  int influences_ = 0;
  DescriptorSetLayout set_layout_;
  PipelineLayout pipeline_layout_;
  ShaderModule shader_;
  Pipeline pipeline_;
  DescriptorPool descriptor_pool_;
  VkDescriptorSet descriptor_set_ = VK_NULL_HANDLE;  // owned by descriptor_pool_
  QueryPool queries_;
  bool timestamps_written_ = false;
  Buffer rest_positions_, rest_normals_, bones_, weights_;
  Buffer palette_, dual_quaternions_;
  Buffer out_positions_, out_normals_;
  // Morphs: per-vertex entry offsets (#V + 1), the entries, a weight per target.
  std::vector<std::size_t> morph_targets_;  // per set, its number of targets
  Buffer morph_offsets_, morph_deltas_, morph_weights_;
  void bind_buffers();
};

}  // namespace kinema::gpu

#include "kinema/gpu/gpu_skinner.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/dual_quaternion.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/morph_job.h"
#include "kinema/shaders/skin_comp.h"

namespace kinema::gpu {

namespace {

constexpr std::uint32_t kWorkgroupSize = 64;  // local_size_x of skin.comp
constexpr std::uint32_t kBindings = 11;
const char* kFile = "gpu skinning";

struct PushConstants {
  std::uint32_t vertex_count;
  std::uint32_t influences;
  std::uint32_t method;
  std::uint32_t morphed;
};

// One entry of a vertex's morph list, as skin.comp's MorphDelta (std430: a
// vec3 and a scalar share 16 bytes).
struct MorphDelta {
  float position[3];
  std::uint32_t target;
  float normal[3];
  float unused;
};
static_assert(sizeof(MorphDelta) == 32, "skin.comp reads 32-byte morph entries");

std::vector<float> to_floats(const Eigen::MatrixXd& M) {
  std::vector<float> out(M.size());
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index c = 0; c < M.cols(); ++c) out[i * M.cols() + c] = static_cast<float>(M(i, c));
  return out;
}

// Workgroups along x and y covering `groups` (skin.comp flattens them back).
VkExtent2D workgroup_grid(std::uint64_t groups, std::uint32_t max_x) {
  const std::uint64_t x = std::min<std::uint64_t>(groups, max_x);
  const std::uint64_t y = x ? (groups + x - 1) / x : 0;
  return {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y)};
}

const VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

}  // namespace

void validate_gpu_skin(const CompactSkin& skin, const Eigen::MatrixXd& V, const Eigen::MatrixXd& N,
                       std::size_t bone_count, const VkPhysicalDeviceLimits& limits) {
  if (V.rows() == 0) throw Error(kFile, "vertices", "the mesh has zero vertices");
  if (V.cols() != 3 || N.cols() != 3 || N.rows() != V.rows())
    throw Error(kFile, "vertices", "positions and normals must both be #V×3 (got " + std::to_string(V.rows()) + "×" +
                                       std::to_string(V.cols()) + " and " + std::to_string(N.rows()) + "×" +
                                       std::to_string(N.cols()) + ")");
  if (skin.influences < 1 || skin.influences > kMaxInfluences ||
      compact_influence_stride(skin.influences) != skin.influences)
    throw Error(kFile, "influences",
                std::to_string(skin.influences) +
                    " influences per vertex; compact skins have 1..8, 12, 16, 24 or 32 (compact_skin.h)");
  const std::size_t vertices = static_cast<std::size_t>(V.rows());
  const std::size_t slots = vertices * static_cast<std::size_t>(skin.influences);
  if (skin.bones().size() != slots || skin.weights.size() != slots)
    throw Error(kFile, "influences",
                "expected " + std::to_string(slots) + " influence slots for " + std::to_string(vertices) +
                    " vertices, got " + std::to_string(skin.bones().size()) + " bones and " +
                    std::to_string(skin.weights.size()) + " weights");
  // The skin knows its largest index; the slots are searched only to name the bad one.
  if (skin.largest_bone() > bone_count)
    for (std::size_t s = 0; s < slots; ++s)
      if (skin.bones()[s] > bone_count)
        throw Error(kFile, "vertex " + std::to_string(s / skin.influences) + " slot " + std::to_string(s % skin.influences),
                    "bone index " + std::to_string(skin.bones()[s]) + " is beyond the palette of " +
                        std::to_string(bone_count + 1) + " entries");
  const std::uint64_t palette_bytes = (static_cast<std::uint64_t>(bone_count) + 1) * 12 * sizeof(float);
  if (palette_bytes > limits.maxStorageBufferRange)
    throw Error(kFile, "palette",
                "a palette of " + std::to_string(bone_count + 1) + " bones needs " + std::to_string(palette_bytes) +
                    " bytes; the device allows storage buffers of " + std::to_string(limits.maxStorageBufferRange));
  const std::uint64_t largest = std::max<std::uint64_t>(static_cast<std::uint64_t>(vertices) * 3 * sizeof(float),
                                                        static_cast<std::uint64_t>(slots) * sizeof(float));
  if (largest > limits.maxStorageBufferRange)
    throw Error(kFile, "vertices",
                std::to_string(vertices) + " vertices need a " + std::to_string(largest) +
                    "-byte buffer; the device allows storage buffers of " + std::to_string(limits.maxStorageBufferRange));
  const std::uint64_t groups = (vertices + kWorkgroupSize - 1) / kWorkgroupSize;
  if (groups > static_cast<std::uint64_t>(limits.maxComputeWorkGroupCount[0]) * limits.maxComputeWorkGroupCount[1])
    throw Error(kFile, "vertices",
                std::to_string(vertices) + " vertices need more workgroups than the device can dispatch");
}

void validate_gpu_morphs(const std::vector<MorphSet>& sets, std::size_t vertex_count,
                         const VkPhysicalDeviceLimits& limits) {
  validate_morphs(kFile, sets, static_cast<Eigen::Index>(vertex_count), nullptr);
  std::uint64_t entries = 0, targets = 0;
  for (const MorphSet& set : sets) {
    targets += set.targets.size();
    for (const MorphTarget& target : set.targets) entries += target.vertices.size();
  }
  if (entries >= 0xffffffffull || targets >= 0xffffffffull)
    throw Error(kFile, "morph targets", std::to_string(entries) + " deltas over " + std::to_string(targets) +
                                            " targets; the shader indexes them with 32 bits");
  for (const auto& [bytes, what] : {std::pair{(vertex_count + 1) * std::uint64_t(4), "per-vertex morph offsets"},
                                    std::pair{entries * sizeof(MorphDelta), "morph deltas"},
                                    std::pair{targets * std::uint64_t(4), "morph weights"}})
    if (bytes > limits.maxStorageBufferRange)
      throw Error(kFile, "morph targets", std::string(what) + " need " + std::to_string(bytes) +
                                              " bytes; the device allows storage buffers of " +
                                              std::to_string(limits.maxStorageBufferRange));
}

GpuSkinner::GpuSkinner(const Context& context) : context_(context) {
  VkDevice device = context.device();
  std::vector<VkDescriptorSetLayoutBinding> bindings(kBindings);
  for (std::uint32_t b = 0; b < kBindings; ++b)
    bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info{};
  set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  set_info.bindingCount = kBindings;
  set_info.pBindings = bindings.data();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
  set_layout_ = DescriptorSetLayout(set_layout, {device});

  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo layout_info{};
  layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
  pipeline_layout_ = PipelineLayout(layout, {device});

  VkShaderModuleCreateInfo module_info{};

  module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  module_info.codeSize = sizeof(kinema_shader_skin_comp);
  module_info.pCode = kinema_shader_skin_comp;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &module_info, nullptr, &module), "vkCreateShaderModule");
  shader_ = ShaderModule(module, {device});

  VkComputePipelineCreateInfo pipeline_info{};

  pipeline_info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  pipeline_info.stage = {};
  pipeline_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pipeline_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipeline_info.stage.module = module;
  pipeline_info.stage.pName = "main";
  pipeline_info.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipeline_info, nullptr, &pipeline),
        "vkCreateComputePipelines");
  pipeline_ = Pipeline(pipeline, {device});

  const VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings};
  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &pool_size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  descriptor_pool_ = DescriptorPool(pool, {device});
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pool;
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &set_layout;
  check(vkAllocateDescriptorSets(device, &allocate, &descriptor_set_), "vkAllocateDescriptorSets");

  if (context.timestamp_period_ns() > 0.0) {
    VkQueryPoolCreateInfo query_info{};
    query_info.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    query_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    query_info.queryCount = 2;
    VkQueryPool queries = VK_NULL_HANDLE;
    check(vkCreateQueryPool(device, &query_info, nullptr, &queries), "vkCreateQueryPool");
    queries_ = QueryPool(queries, {device});
  }
}

void GpuSkinner::upload(const CompactSkin& skin, const Eigen::MatrixXd& V, const Eigen::MatrixXd& N,
                        std::size_t bone_count) {
  validate_gpu_skin(skin, V, N, bone_count, context_.properties().limits);
  vertex_count_ = static_cast<std::size_t>(V.rows());
  bone_count_ = bone_count;
  influences_ = skin.influences;
  const VkDeviceSize vec3s = vertex_count_ * 3 * sizeof(float);
  const std::vector<float> positions = to_floats(V), normals = to_floats(N);
  rest_positions_ = Buffer(context_, vec3s, kStorage, Placement::DeviceLocal);
  rest_positions_.upload(positions.data(), vec3s);
  rest_normals_ = Buffer(context_, vec3s, kStorage, Placement::DeviceLocal);
  rest_normals_.upload(normals.data(), vec3s);

  std::vector<std::uint32_t> pairs((skin.bones().size() + 1) / 2, 0);
  for (std::size_t s = 0; s < skin.bones().size(); ++s)
    pairs[s / 2] |= static_cast<std::uint32_t>(skin.bones()[s]) << (16 * (s % 2));
  bones_ = Buffer(context_, pairs.size() * sizeof(std::uint32_t), kStorage, Placement::DeviceLocal);
  bones_.upload(pairs.data(), bones_.size());
  weights_ = Buffer(context_, skin.weights.size() * sizeof(float), kStorage, Placement::DeviceLocal);
  weights_.upload(skin.weights.data(), weights_.size());

  palette_ = Buffer(context_, (bone_count + 1) * 12 * sizeof(float), kStorage, Placement::HostVisible);
  dual_quaternions_ = Buffer(context_, (bone_count + 1) * 8 * sizeof(float), kStorage, Placement::HostVisible);
  const VkBufferUsageFlags output = kStorage | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  out_positions_ = Buffer(context_, vec3s, output, Placement::DeviceLocal);
  out_normals_ = Buffer(context_, vec3s, output, Placement::DeviceLocal);
  update_palette(Transforms(bone_count, Eigen::Affine3d::Identity()));
  // No morphs: the bindings still need buffers, never read (morphed = 0).
  morph_targets_.clear();
  morph_offsets_ = Buffer(context_, 16, kStorage, Placement::DeviceLocal);
  morph_deltas_ = Buffer(context_, sizeof(MorphDelta), kStorage, Placement::DeviceLocal);
  morph_weights_ = Buffer(context_, 16, kStorage, Placement::HostVisible);
  bind_buffers();
  timestamps_written_ = false;
}

void GpuSkinner::upload_model(const Model& model) {
  upload(model.skin, model.V, model.N, model.skeleton.size());
  if (!model.morphs.empty()) upload_morphs(model.morphs);
}

void GpuSkinner::upload_morphs(const std::vector<MorphSet>& sets) {
  if (vertex_count_ == 0) throw Error(kFile, "morph targets", "upload_morphs() before upload()");
  validate_gpu_morphs(sets, vertex_count_, context_.properties().limits);
  // Each vertex's entries together, target after target (set after set).
  std::vector<std::uint32_t> offsets(vertex_count_ + 1, 0);
  for (const MorphSet& set : sets)
    for (const MorphTarget& target : set.targets)
      for (const int v : target.vertices) ++offsets[v + 1];
  for (std::size_t v = 0; v < vertex_count_; ++v) offsets[v + 1] += offsets[v];
  std::vector<MorphDelta> deltas(std::max<std::size_t>(offsets.back(), 1), MorphDelta{});
  std::vector<std::uint32_t> next(offsets.begin(), offsets.end() - 1);
  std::uint32_t flat = 0;
  morph_targets_.clear();
  for (const MorphSet& set : sets) {
    morph_targets_.push_back(set.targets.size());
    for (const MorphTarget& target : set.targets) {
      for (std::size_t k = 0; k < target.vertices.size(); ++k) {
        MorphDelta& d = deltas[next[target.vertices[k]]++];
        for (int c = 0; c < 3; ++c) {
          d.position[c] = static_cast<float>(target.position_deltas(k, c));
          d.normal[c] = target.normal_deltas.rows() ? static_cast<float>(target.normal_deltas(k, c)) : 0.0f;
        }
        d.target = flat;
      }
      ++flat;
    }
  }
  morph_offsets_ = Buffer(context_, offsets.size() * sizeof(std::uint32_t), kStorage, Placement::DeviceLocal);
  morph_offsets_.upload(offsets.data(), morph_offsets_.size());
  morph_deltas_ = Buffer(context_, deltas.size() * sizeof(MorphDelta), kStorage, Placement::DeviceLocal);
  morph_deltas_.upload(deltas.data(), morph_deltas_.size());
  morph_weights_ = Buffer(context_, std::max<std::size_t>(flat, 1) * sizeof(float), kStorage, Placement::HostVisible);
  bind_buffers();
  update_morph_weights(default_morph_weights(sets));
}

void GpuSkinner::update_morph_weights(const MorphWeights& weights) {
  bool fits = weights.size() == morph_targets_.size();
  for (std::size_t s = 0; fits && s < weights.size(); ++s) fits = weights[s].size() == morph_targets_[s];
  if (!fits)
    throw Error(kFile, "morph weights", "weights do not match the " + std::to_string(morph_targets_.size()) +
                                            " morph sets given to upload_morphs()");
  const std::vector<float> flat = flat_morph_weights(weights);
  for (const float w : flat)
    if (!std::isfinite(w)) throw Error(kFile, "morph weights", "a weight is not finite (in single precision)");
  if (!flat.empty()) morph_weights_.upload(flat.data(), flat.size() * sizeof(float));
}

void GpuSkinner::bind_buffers() {
  const Buffer* buffers[kBindings] = {&rest_positions_, &rest_normals_,   &bones_,         &weights_,
                                      &palette_,        &dual_quaternions_, &out_positions_, &out_normals_,
                                      &morph_offsets_,  &morph_deltas_,   &morph_weights_};
  VkDescriptorBufferInfo infos[kBindings];
  VkWriteDescriptorSet writes[kBindings];
  for (std::uint32_t b = 0; b < kBindings; ++b) {
    infos[b] = {buffers[b]->get(), 0, VK_WHOLE_SIZE};
    writes[b] = {};
    writes[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[b].dstSet = descriptor_set_;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[b].pBufferInfo = &infos[b];
  }
  vkUpdateDescriptorSets(context_.device(), kBindings, writes, 0, nullptr);
}

void GpuSkinner::update_palette(const Transforms& T) {
  if (vertex_count_ == 0) throw Error(kFile, "palette", "update_palette() before upload()");
  if (T.size() != bone_count_)
    throw Error(kFile, "palette",
                std::to_string(T.size()) + " transforms for a skin of " + std::to_string(bone_count_) + " bones");
  std::vector<float> palette;
  bone_palette(T, palette);
  palette_.upload(palette.data(), palette.size() * sizeof(float));
  // Dual quaternions in double precision, exactly as the CPU reference derives them.
  std::vector<float> dq((bone_count_ + 1) * 8);
  for (std::size_t i = 0; i <= bone_count_; ++i) {
    const DualQuaternion Q = dual_quaternion_from_transform(i < bone_count_ ? T[i] : Eigen::Affine3d::Identity());
    const double values[8] = {Q.real.x(), Q.real.y(), Q.real.z(), Q.real.w(),
                              Q.dual.x(), Q.dual.y(), Q.dual.z(), Q.dual.w()};
    for (int c = 0; c < 8; ++c) dq[i * 8 + c] = static_cast<float>(values[c]);
  }
  dual_quaternions_.upload(dq.data(), dq.size() * sizeof(float));
}

void GpuSkinner::record_dispatch(VkCommandBuffer cmd) {
  if (vertex_count_ == 0) throw Error(kFile, "dispatch", "record_dispatch() before upload()");
  if (queries_) {
    vkCmdResetQueryPool(cmd, queries_.get(), 0, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_.get(), 0);
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &descriptor_set_, 0,
                          nullptr);
  const PushConstants push{static_cast<std::uint32_t>(vertex_count_), static_cast<std::uint32_t>(influences_),
                           method_ == SkinningMethod::Dqs ? 1u : 0u, morph_targets_.empty() ? 0u : 1u};
  vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  const VkExtent2D grid = workgroup_grid((vertex_count_ + kWorkgroupSize - 1) / kWorkgroupSize,
                                         context_.properties().limits.maxComputeWorkGroupCount[0]);
  vkCmdDispatch(cmd, grid.width, grid.height, 1);
  if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries_.get(), 1);
  // The outputs feed vertex input (drawing) and transfers (read-back, staging).
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                       0, 1, &barrier, 0, nullptr, 0, nullptr);
  timestamps_written_ = static_cast<bool>(queries_);
}

void GpuSkinner::skin(const Transforms& T) {
  update_palette(T);
  context_.submit_and_wait([&](VkCommandBuffer cmd) { record_dispatch(cmd); });
}

void GpuSkinner::read_back(std::vector<float>& positions, std::vector<float>& normals) const {
  if (vertex_count_ == 0) throw Error(kFile, "read back", "read_back() before upload()");
  positions.resize(vertex_count_ * 3);
  normals.resize(vertex_count_ * 3);
  out_positions_.download(positions.data(), positions.size() * sizeof(float));
  out_normals_.download(normals.data(), normals.size() * sizeof(float));
}

double GpuSkinner::last_dispatch_ms() const {
  if (!timestamps_written_) return -1.0;
  std::uint64_t ticks[2] = {0, 0};
  const VkResult result = vkGetQueryPoolResults(context_.device(), queries_.get(), 0, 2, sizeof(ticks), ticks,
                                                sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT);
  if (result != VK_SUCCESS) return -1.0;
  return static_cast<double>(ticks[1] - ticks[0]) * context_.timestamp_period_ns() * 1e-6;
}

}  // namespace kinema::gpu

#include "kinema/gpu/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "kinema/runtime/error.h"
#include "kinema/shaders/scene_line_frag.h"
#include "kinema/shaders/scene_line_vert.h"
#include "kinema/shaders/scene_lit_frag.h"
#include "kinema/shaders/scene_lit_vert.h"
#include "kinema/shaders/scene_textured_frag.h"
#include "kinema/shaders/scene_textured_vert.h"

namespace kinema::gpu {

namespace {

struct PushConstants {
  glm::mat4 view_projection;
  glm::vec4 light_direction;
};

const glm::vec4 kMeshColour(0.72f, 0.74f, 0.78f, 1.0f);
const glm::vec4 kWireColour(0.1f, 0.12f, 0.16f, 1.0f);
const glm::vec4 kGridColour(0.45f, 0.45f, 0.48f, 1.0f);
const glm::vec4 kSelectedColour(1.0f, 0.75f, 0.1f, 1.0f);
// Bones by depth in the tree, cycling.
const glm::vec4 kDepthColours[] = {{0.25f, 0.5f, 0.95f, 1.0f}, {0.3f, 0.8f, 0.45f, 1.0f}, {0.9f, 0.35f, 0.35f, 1.0f},
                                   {0.75f, 0.45f, 0.9f, 1.0f}, {0.3f, 0.8f, 0.85f, 1.0f}, {0.85f, 0.6f, 0.3f, 1.0f}};

ShaderModule make_module(VkDevice device, const std::uint32_t* code, std::size_t bytes) {
  VkShaderModuleCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  info.codeSize = bytes;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return ShaderModule(module, {device});
}

struct PipelineShape {
  VkShaderModule vertex, fragment;
  std::vector<std::uint32_t> strides;  // binding b feeds location b
  std::vector<VkFormat> formats;
  VkPrimitiveTopology topology;
  VkPolygonMode polygon_mode;
  // Ghosts: the last binding is read per instance, colours blend by their
  // alpha over what is drawn, and depth is tested but not written.
  bool translucent = false;
};

Pipeline make_pipeline(VkDevice device, VkPipelineLayout layout, VkRenderPass render_pass, std::uint32_t subpass,
                       VkSampleCountFlagBits samples, const PipelineShape& shape) {
  VkPipelineShaderStageCreateInfo stages[2] = {};
  stages[0].sType = stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = shape.vertex;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = shape.fragment;
  stages[1].pName = "main";

  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
  for (std::uint32_t b = 0; b < shape.strides.size(); ++b) {
    const bool per_instance = shape.translucent && b + 1 == shape.strides.size();
    bindings.push_back({b, shape.strides[b], per_instance ? VK_VERTEX_INPUT_RATE_INSTANCE : VK_VERTEX_INPUT_RATE_VERTEX});
    attributes.push_back({b, b, shape.formats[b], 0});
  }
  VkPipelineVertexInputStateCreateInfo input{};
  input.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
  input.vertexBindingDescriptionCount = static_cast<std::uint32_t>(bindings.size());
  input.pVertexBindingDescriptions = bindings.data();
  input.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(attributes.size());
  input.pVertexAttributeDescriptions = attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{};
  assembly.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
  assembly.topology = shape.topology;
  VkPipelineViewportStateCreateInfo viewport{};
  viewport.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{};
  raster.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
  raster.polygonMode = shape.polygon_mode;
  raster.cullMode = VK_CULL_MODE_NONE;  // rigs come with either winding
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{};
  multisample.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
  multisample.rasterizationSamples = samples;
  VkPipelineDepthStencilStateCreateInfo depth{};
  depth.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = shape.translucent ? VK_FALSE : VK_TRUE;
  depth.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState blend_attachment{};
  blend_attachment.colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  if (shape.translucent) {
    blend_attachment.blendEnable = VK_TRUE;
    blend_attachment.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    blend_attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend_attachment.colorBlendOp = VK_BLEND_OP_ADD;
    blend_attachment.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blend_attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blend_attachment.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blend{};
  blend.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
  blend.attachmentCount = 1;
  blend.pAttachments = &blend_attachment;
  const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{};
  dynamic.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkGraphicsPipelineCreateInfo info{};

  info.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout;
  info.renderPass = render_pass;
  info.subpass = subpass;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline), "vkCreateGraphicsPipelines");
  return Pipeline(pipeline, {device});
}

// Triangles in structure-of-arrays form, as the lit pipeline's three bindings read them.
struct Solids {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> colours;
  void triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec4& colour) {
    glm::vec3 n = glm::cross(b - a, c - a);
    const float length = glm::length(n);
    n = length > 0.0f ? n / length : glm::vec3(0, 1, 0);
    for (const glm::vec3& p : {a, b, c}) {
      positions.push_back(p);
      normals.push_back(n);
      colours.push_back(colour);
    }
  }
  // Apexes a, b around a ring of four points.
  void octahedron(const glm::vec3& a, const glm::vec3& b, const glm::vec3 ring[4], const glm::vec4& colour) {
    for (int k = 0; k < 4; ++k) {
      triangle(a, ring[(k + 1) % 4], ring[k], colour);
      triangle(b, ring[k], ring[(k + 1) % 4], colour);
    }
  }
};

struct Lines {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colours;
  void segment(const glm::vec3& a, const glm::vec3& b, const glm::vec4& colour) {
    positions.push_back(a);
    positions.push_back(b);
    colours.push_back(colour);
    colours.push_back(colour);
  }
};

glm::vec3 to_glm(const Eigen::Vector3d& v) { return glm::vec3(float(v.x()), float(v.y()), float(v.z())); }

int tree_depth(const Skeleton& skeleton, int bone) {
  int depth = 0;
  // Bounded by #bones so that a malformed parent cycle cannot loop forever.
  for (int p = skeleton[bone].parent; p >= 0 && p < int(skeleton.size()) && depth < int(skeleton.size());
       p = skeleton[p].parent)
    ++depth;
  return depth;
}

void add_bones(const Skeleton& skeleton, const Transforms& T, int selected, Solids& solids) {
  for (std::size_t i = 0; i < skeleton.size() && i < T.size(); ++i) {
    const Bone& bone = skeleton[i];
    if (!(bone.length > 0.0)) continue;
    const Eigen::Affine3d M = T[i] * bone.rest_T;
    const double L = bone.length;
    auto at = [&](double x, double y, double z) { return to_glm(M * Eigen::Vector3d(x, y, z)); };
    const glm::vec3 ring[4] = {at(0.15 * L, 0.1 * L, 0), at(0.15 * L, 0, 0.1 * L), at(0.15 * L, -0.1 * L, 0),
                               at(0.15 * L, 0, -0.1 * L)};
    const glm::vec4 colour = int(i) == selected ? kSelectedColour
                                                : kDepthColours[tree_depth(skeleton, int(i)) % std::size(kDepthColours)];
    solids.octahedron(at(0, 0, 0), at(L, 0, 0), ring, colour);
  }
}

void add_marker(const Marker& marker, Solids& solids) {
  const glm::vec3 p = marker.position;
  const float r = marker.radius;
  const glm::vec3 ring[4] = {p + glm::vec3(r, 0, 0), p + glm::vec3(0, 0, r), p + glm::vec3(-r, 0, 0),
                             p + glm::vec3(0, 0, -r)};
  solids.octahedron(p + glm::vec3(0, r, 0), p - glm::vec3(0, r, 0), ring, marker.colour);
}

void add_grid(const glm::vec3& box_min, const glm::vec3& box_max, Lines& lines) {
  const glm::vec3 size = box_max - box_min;
  const float half = 0.75f * std::max({size.x, size.z, 0.5f * size.y, 1e-6f});
  // A round spacing giving roughly ten to twenty cells across.
  const float spacing = std::pow(10.0f, std::floor(std::log10(half / 5.0f)));
  const int cells = static_cast<int>(std::ceil(half / spacing));
  const glm::vec3 centre = 0.5f * (box_min + box_max);
  const float cx = std::round(centre.x / spacing) * spacing, cz = std::round(centre.z / spacing) * spacing;
  const float y = box_min.y, extent = cells * spacing;
  for (int k = -cells; k <= cells; ++k) {
    const float o = k * spacing;
    lines.segment({cx + o, y, cz - extent}, {cx + o, y, cz + extent}, kGridColour);
    lines.segment({cx - extent, y, cz + o}, {cx + extent, y, cz + o}, kGridColour);
  }
}

// Host-visible buffer for per-frame data, grown when too small.
void fit(const Context& context, Buffer& buffer, VkDeviceSize bytes) {
  if (bytes == 0 || (buffer.get() != VK_NULL_HANDLE && buffer.size() >= bytes)) return;
  buffer = Buffer(context, std::max<VkDeviceSize>(bytes, 4096), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                  Placement::HostVisible);
}

template <typename T>
Buffer static_buffer(const Context& context, const std::vector<T>& data, VkBufferUsageFlags usage) {
  Buffer buffer(context, data.size() * sizeof(T), usage, Placement::DeviceLocal);
  buffer.upload(data.data(), buffer.size());
  return buffer;
}

}  // namespace

glm::vec3 bone_colour(int bone) {
  const float hue = std::fmod(0.61803398875f * float(bone) + 0.1f, 1.0f) * 6.0f;
  const float x = 1.0f - std::abs(std::fmod(hue, 2.0f) - 1.0f);
  glm::vec3 rgb = hue < 1 ? glm::vec3(1, x, 0) : hue < 2 ? glm::vec3(x, 1, 0) : hue < 3 ? glm::vec3(0, 1, x)
                : hue < 4 ? glm::vec3(0, x, 1) : hue < 5 ? glm::vec3(x, 0, 1) : glm::vec3(1, 0, x);
  return 0.15f + 0.8f * rgb;
}

SceneRenderer::SceneRenderer(const Context& context, VkRenderPass render_pass, std::uint32_t subpass,
                             VkSampleCountFlagBits samples, std::uint32_t frames_in_flight)
    : context_(context), polygon_mode_line_(context.features().fillModeNonSolid == VK_TRUE) {
  if (frames_in_flight < 1) throw Error("vulkan", "scene renderer", "frames_in_flight must be at least 1");
  VkDevice device = context.device();
  const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo layout_info{};
  layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
  layout_ = PipelineLayout(layout, {device});

  VkDescriptorSetLayoutBinding sampler_binding{};
  sampler_binding.binding = 0;
  sampler_binding.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  sampler_binding.descriptorCount = 1;
  sampler_binding.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
  VkDescriptorSetLayoutCreateInfo set_info{};
  set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  set_info.bindingCount = 1;
  set_info.pBindings = &sampler_binding;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
  texture_set_layout_ = DescriptorSetLayout(set_layout, {device});
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  VkPipelineLayout textured_layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &layout_info, nullptr, &textured_layout), "vkCreatePipelineLayout");
  textured_layout_ = PipelineLayout(textured_layout, {device});

  lit_vert_ = make_module(device, kinema_shader_scene_lit_vert, sizeof(kinema_shader_scene_lit_vert));
  lit_frag_ = make_module(device, kinema_shader_scene_lit_frag, sizeof(kinema_shader_scene_lit_frag));
  textured_vert_ = make_module(device, kinema_shader_scene_textured_vert, sizeof(kinema_shader_scene_textured_vert));
  textured_frag_ = make_module(device, kinema_shader_scene_textured_frag, sizeof(kinema_shader_scene_textured_frag));
  line_vert_ = make_module(device, kinema_shader_scene_line_vert, sizeof(kinema_shader_scene_line_vert));
  line_frag_ = make_module(device, kinema_shader_scene_line_frag, sizeof(kinema_shader_scene_line_frag));
  const VkFormat vec2 = VK_FORMAT_R32G32_SFLOAT, vec3 = VK_FORMAT_R32G32B32_SFLOAT, vec4 = VK_FORMAT_R32G32B32A32_SFLOAT;
  lit_ = make_pipeline(device, layout, render_pass, subpass, samples,
                       {lit_vert_.get(), lit_frag_.get(), {12, 12, 16}, {vec3, vec3, vec4},
                        VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_POLYGON_MODE_FILL});
  textured_ = make_pipeline(device, textured_layout, render_pass, subpass, samples,
                            {textured_vert_.get(), textured_frag_.get(), {12, 12, 16, 8}, {vec3, vec3, vec4, vec2},
                             VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_POLYGON_MODE_FILL});
  lines_ = make_pipeline(device, layout, render_pass, subpass, samples,
                         {line_vert_.get(), line_frag_.get(), {12, 16}, {vec3, vec4},
                          VK_PRIMITIVE_TOPOLOGY_LINE_LIST, VK_POLYGON_MODE_FILL});
  ghost_ = make_pipeline(device, layout, render_pass, subpass, samples,
                         {lit_vert_.get(), lit_frag_.get(), {12, 12, 16}, {vec3, vec3, vec4},
                          VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_POLYGON_MODE_FILL, true});
  if (polygon_mode_line_)
    wire_ = make_pipeline(device, layout, render_pass, subpass, samples,
                          {line_vert_.get(), line_frag_.get(), {12, 16}, {vec3, vec4},
                           VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_POLYGON_MODE_LINE});
  frames_.resize(frames_in_flight);
}

void SceneRenderer::set_mesh(const GpuSkinner& skinner, const Eigen::MatrixXi& F, const CompactSkin& skin) {
  const std::size_t vertices = skinner.vertex_count();
  if (vertices == 0) throw Error("scene renderer", "mesh", "the skinner has no mesh uploaded");
  if (F.rows() == 0 || F.cols() != 3)
    throw Error("scene renderer", "faces", "expected #F×3 triangles, got " + std::to_string(F.rows()) + "×" +
                                               std::to_string(F.cols()));
  if (skin.vertex_count() != vertices)
    throw Error("scene renderer", "influences", "the skin does not match the skinner's vertex count");
  std::vector<std::uint32_t> triangles(F.size());
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int index = F(f, c);
      if (index < 0 || std::size_t(index) >= vertices)
        throw Error("scene renderer", "face " + std::to_string(f),
                    "vertex index " + std::to_string(index) + " outside [0, " + std::to_string(vertices) + ")");
      triangles[f * 3 + c] = std::uint32_t(index);
    }
    if (!polygon_mode_line_)
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t a = std::uint32_t(F(f, c)), b = std::uint32_t(F(f, (c + 1) % 3));
        edges.insert({std::min(a, b), std::max(a, b)});
      }
  }
  std::vector<glm::vec4> plain(vertices, kMeshColour), wire(vertices, kWireColour), weighted(vertices);
  for (std::size_t j = 0; j < vertices; ++j) {
    glm::vec3 colour(0.0f);
    for (int k = 0; k < skin.influences; ++k)
      colour += skin.weights[j * skin.influences + k] * bone_colour(skin.bones()[j * skin.influences + k]);
    weighted[j] = glm::vec4(colour, 1.0f);
  }
  const VkBufferUsageFlags vertex = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, index = VK_BUFFER_USAGE_INDEX_BUFFER_BIT;
  triangle_indices_ = static_buffer(context_, triangles, index);
  triangles_ = triangles;
  mesh_index_count_ = std::uint32_t(triangles.size());
  if (!polygon_mode_line_) {
    std::vector<std::uint32_t> edge_list;
    for (const auto& [a, b] : edges) edge_list.insert(edge_list.end(), {a, b});
    edge_indices_ = static_buffer(context_, edge_list, index);
    edge_index_count_ = std::uint32_t(edge_list.size());
  }
  plain_colours_ = static_buffer(context_, plain, vertex);
  weight_colours_ = static_buffer(context_, weighted, vertex);
  wire_colours_ = static_buffer(context_, wire, vertex);
  skinner_ = &skinner;
  material_ranges_.clear();
}

void SceneRenderer::set_materials(const Eigen::MatrixXd& UV, const std::vector<int>& face_material,
                                  const std::vector<Material>& materials, const std::vector<Texture>& textures) {
  if (!skinner_) throw Error("scene renderer", "materials", "set_mesh comes first");
  const std::size_t vertices = skinner_->vertex_count(), faces = mesh_index_count_ / 3;
  material_ranges_.clear();
  if (face_material.empty()) return;
  if (face_material.size() != faces)
    throw Error("scene renderer", "materials", std::to_string(face_material.size()) + " face materials for " +
                                                   std::to_string(faces) + " faces");
  bool textured = false;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const int t = materials[m].base_colour_texture;
    if (t < -1 || t >= static_cast<int>(textures.size()))
      throw Error("scene renderer", "materials[" + std::to_string(m) + "]", "names a texture that does not exist");
    textured |= t >= 0;
  }
  if (UV.size() != 0 && (UV.rows() != static_cast<Eigen::Index>(vertices) || UV.cols() != 2))
    throw Error("scene renderer", "uv", "texture coordinates are not #V×2");
  if (textured && UV.size() == 0) throw Error("scene renderer", "uv", "a material has a texture but the mesh has no UV");

  // Factors per vertex (unwelded meshes: a vertex belongs to one material);
  // faces without a material keep the clay grey, decoded to linear light.
  auto linear = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  const glm::vec4 clay(linear(kMeshColour.r), linear(kMeshColour.g), linear(kMeshColour.b), 1.0f);
  std::vector<glm::vec4> factors(vertices, clay);
  std::vector<glm::vec2> uvs(vertices, glm::vec2(0.0f));
  for (std::size_t j = 0; j < vertices && UV.size() != 0; ++j) uvs[j] = glm::vec2(float(UV(j, 0)), float(UV(j, 1)));
  std::vector<std::uint32_t> slot_of_face(faces);
  const std::uint32_t white = static_cast<std::uint32_t>(textures.size());
  bool any = false;
  for (std::size_t f = 0; f < faces; ++f) {
    const int m = face_material[f];
    if (m < -1 || m >= static_cast<int>(materials.size()))
      throw Error("scene renderer", "face " + std::to_string(f), "material " + std::to_string(m) + " does not exist");
    slot_of_face[f] = m >= 0 && materials[m].base_colour_texture >= 0 ? std::uint32_t(materials[m].base_colour_texture) : white;
    if (m < 0) continue;
    any = true;
    const Eigen::Vector4d& c = materials[m].base_colour;
    for (int k = 0; k < 3; ++k)
      factors[triangles_[3 * f + k]] = glm::vec4(float(c(0)), float(c(1)), float(c(2)), float(c(3)));
  }
  if (!any) return;

  std::vector<std::unique_ptr<GpuTexture>> uploaded;
  for (const Texture& texture : textures) uploaded.push_back(std::make_unique<GpuTexture>(context_, texture));
  Texture plain;
  plain.width = plain.height = 1;
  plain.set_rgba({255, 255, 255, 255});
  plain.mipmaps = false;
  plain.mag_filter = plain.min_filter = TextureFilter::Nearest;
  uploaded.push_back(std::make_unique<GpuTexture>(context_, plain));

  VkDevice device = context_.device();
  const std::uint32_t sets = static_cast<std::uint32_t>(uploaded.size());
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sets};
  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = sets;
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  DescriptorPool new_pool(pool, {device});
  const std::vector<VkDescriptorSetLayout> layouts(sets, texture_set_layout_.get());
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pool;
  allocate.descriptorSetCount = sets;
  allocate.pSetLayouts = layouts.data();
  std::vector<VkDescriptorSet> new_sets(sets);
  check(vkAllocateDescriptorSets(device, &allocate, new_sets.data()), "vkAllocateDescriptorSets");
  for (std::uint32_t k = 0; k < sets; ++k) {
    const VkDescriptorImageInfo image{uploaded[k]->sampler(), uploaded[k]->view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstSet = new_sets[k];
    write.dstBinding = 0;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    write.pImageInfo = &image;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
  }
  base_colours_ = static_buffer(context_, factors, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  uvs_ = static_buffer(context_, uvs, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  descriptor_pool_ = std::move(new_pool);
  texture_sets_ = std::move(new_sets);
  textures_ = std::move(uploaded);
  for (std::size_t f = 0; f < faces; ++f) {
    if (material_ranges_.empty() || material_ranges_.back().set != slot_of_face[f])
      material_ranges_.push_back({std::uint32_t(3 * f), 0, slot_of_face[f]});
    material_ranges_.back().index_count += 3;
  }
}

void SceneRenderer::prepare(std::uint32_t frame_index, const SceneView& view) {
  if (frame_index >= frames_.size()) throw Error("scene renderer", "prepare", "frame slot out of range");
  Frame& frame = frames_[frame_index];
  frame.camera = view.camera;
  frame.show_mesh = view.show_mesh;
  frame.weight_colours = view.weight_colours;
  frame.wireframe = view.wireframe;
  frame.materials = view.materials;
  frame.ghost_positions.clear();
  frame.ghost_normals.clear();
  std::vector<glm::vec4> ghost_colours;
  for (const Ghost& ghost : view.ghosts) {
    if (!skinner_ || !ghost.skinner || ghost.skinner->vertex_count() != skinner_->vertex_count())
      throw Error("scene renderer", "ghosts", "a ghost's skinner does not hold the mesh set_mesh gave");
    frame.ghost_positions.push_back(ghost.skinner->positions_buffer());
    frame.ghost_normals.push_back(ghost.skinner->normals_buffer());
    ghost_colours.push_back(ghost.colour);
  }
  fit(context_, frame.ghost_colours, ghost_colours.size() * 16);
  if (!ghost_colours.empty()) frame.ghost_colours.upload(ghost_colours.data(), ghost_colours.size() * 16, 0);

  Solids solids;
  if (view.show_bones && view.skeleton && view.T) add_bones(*view.skeleton, *view.T, view.selected_bone, solids);
  for (const Marker& marker : view.markers) add_marker(marker, solids);
  Lines lines;
  if (view.show_grid) add_grid(view.box_min, view.box_max, lines);
  frame.grid_vertices = std::uint32_t(lines.positions.size());
  for (const LineSegment& line : view.lines) lines.segment(line.a, line.b, line.colour);

  frame.solid_vertices = std::uint32_t(solids.positions.size());
  const VkDeviceSize n = solids.positions.size();
  fit(context_, frame.solids, n * (12 + 12 + 16));
  if (n) {
    frame.solids.upload(solids.positions.data(), n * 12, 0);
    frame.solids.upload(solids.normals.data(), n * 12, n * 12);
    frame.solids.upload(solids.colours.data(), n * 16, n * 24);
  }
  frame.line_vertices = std::uint32_t(lines.positions.size());
  const VkDeviceSize m = lines.positions.size();
  fit(context_, frame.lines, m * (12 + 16));
  if (m) {
    frame.lines.upload(lines.positions.data(), m * 12, 0);
    frame.lines.upload(lines.colours.data(), m * 16, m * 12);
  }
}

void SceneRenderer::record(VkCommandBuffer cmd, std::uint32_t frame_index, VkExtent2D extent) const {
  if (frame_index >= frames_.size()) throw Error("scene renderer", "record", "frame slot out of range");
  const Frame& frame = frames_[frame_index];
  const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  // A headlight a little above the eye keeps every visible side lit.
  const glm::vec3 towards_eye = frame.camera.eye - frame.camera.target;
  PushConstants push{frame.camera.view_projection(),
                     glm::vec4(towards_eye + 0.5f * glm::length(towards_eye) * glm::vec3(0, 1, 0), 0.0f)};
  vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                     &push);
  const VkDeviceSize zero = 0;

  if (frame.show_mesh && skinner_) {
    if (frame.wireframe) {
      const VkBuffer buffers[2] = {skinner_->positions_buffer(), wire_colours_.get()};
      const VkDeviceSize offsets[2] = {0, 0};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, polygon_mode_line_ ? wire_.get() : lines_.get());
      vkCmdBindVertexBuffers(cmd, 0, 2, buffers, offsets);
      vkCmdBindIndexBuffer(cmd, polygon_mode_line_ ? triangle_indices_.get() : edge_indices_.get(), 0,
                           VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, polygon_mode_line_ ? mesh_index_count_ : edge_index_count_, 1, 0, 0, 0);
    } else if (frame.materials && !frame.weight_colours && !material_ranges_.empty()) {
      const VkBuffer buffers[4] = {skinner_->positions_buffer(), skinner_->normals_buffer(), base_colours_.get(),
                                   uvs_.get()};
      const VkDeviceSize offsets[4] = {0, 0, 0, 0};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, textured_.get());
      vkCmdPushConstants(cmd, textured_layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(push), &push);
      vkCmdBindVertexBuffers(cmd, 0, 4, buffers, offsets);
      vkCmdBindIndexBuffer(cmd, triangle_indices_.get(), 0, VK_INDEX_TYPE_UINT32);
      for (const DrawRange& range : material_ranges_) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, textured_layout_.get(), 0, 1,
                                &texture_sets_[range.set], 0, nullptr);
        vkCmdDrawIndexed(cmd, range.index_count, 1, range.first_index, 0, 0);
      }
    } else {
      const VkBuffer buffers[3] = {skinner_->positions_buffer(), skinner_->normals_buffer(),
                                   frame.weight_colours ? weight_colours_.get() : plain_colours_.get()};
      const VkDeviceSize offsets[3] = {0, 0, 0};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lit_.get());
      vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
      vkCmdBindIndexBuffer(cmd, triangle_indices_.get(), 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, mesh_index_count_, 1, 0, 0, 0);
    }
  }
  const VkDeviceSize m = frame.line_vertices;
  const VkBuffer line_buffers[2] = {frame.lines.get(), frame.lines.get()};
  const VkDeviceSize line_offsets[2] = {zero, m * 12};
  if (frame.grid_vertices) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lines_.get());
    vkCmdBindVertexBuffers(cmd, 0, 2, line_buffers, line_offsets);
    vkCmdDraw(cmd, frame.grid_vertices, 1, 0, 0);
  }
  if (!frame.ghost_positions.empty()) {
    // Instance g reads ghost g's colour; one draw per ghost, each from its own skinner.
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ghost_.get());
    vkCmdBindIndexBuffer(cmd, triangle_indices_.get(), 0, VK_INDEX_TYPE_UINT32);
    for (std::size_t g = 0; g < frame.ghost_positions.size(); ++g) {
      const VkBuffer buffers[3] = {frame.ghost_positions[g], frame.ghost_normals[g], frame.ghost_colours.get()};
      const VkDeviceSize offsets[3] = {0, 0, 0};
      vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
      vkCmdDrawIndexed(cmd, mesh_index_count_, 1, 0, 0, std::uint32_t(g));
    }
  }
  if (frame.solid_vertices == 0 && frame.line_vertices == frame.grid_vertices) return;
  // The skeleton and overlays show through the mesh.
  VkClearAttachment clear{};
  clear.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
  clear.clearValue.depthStencil = {1.0f, 0};
  const VkClearRect rect{scissor, 0, 1};
  vkCmdClearAttachments(cmd, 1, &clear, 1, &rect);
  if (frame.solid_vertices) {
    const VkDeviceSize n = frame.solid_vertices;
    const VkBuffer buffers[3] = {frame.solids.get(), frame.solids.get(), frame.solids.get()};
    const VkDeviceSize offsets[3] = {zero, n * 12, n * 24};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lit_.get());
    vkCmdBindVertexBuffers(cmd, 0, 3, buffers, offsets);
    vkCmdDraw(cmd, frame.solid_vertices, 1, 0, 0);
  }
  if (frame.line_vertices > frame.grid_vertices) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lines_.get());
    vkCmdBindVertexBuffers(cmd, 0, 2, line_buffers, line_offsets);
    vkCmdDraw(cmd, frame.line_vertices - frame.grid_vertices, 1, frame.grid_vertices, 0);
  }
}

}  // namespace kinema::gpu

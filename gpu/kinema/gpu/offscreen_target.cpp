#include "kinema/gpu/offscreen_target.h"

#include <stb_image_write.h>

#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema::gpu {

namespace {

VkFormat first_supported(VkPhysicalDevice device, std::initializer_list<VkFormat> candidates,
                         VkFormatFeatureFlags needed) {
  for (VkFormat format : candidates) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(device, format, &properties);
    if ((properties.optimalTilingFeatures & needed) == needed) return format;
  }
  return VK_FORMAT_UNDEFINED;
}

void make_image(const Context& context, std::uint32_t width, std::uint32_t height, VkFormat format,
                VkImageUsageFlags usage, VkImageAspectFlags aspect, ImageHandle& image, MemoryHandle& memory,
                ImageView& view) {
  VkDevice device = context.device();
  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage raw = VK_NULL_HANDLE;
  check(vkCreateImage(device, &info, nullptr, &raw), "vkCreateImage");
  image = ImageHandle(raw, {device});
  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, raw, &requirements);
  int type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type < 0) type = context.find_memory_type(requirements.memoryTypeBits, 0);
  if (type < 0) throw Error("vulkan", "offscreen target", "no memory type fits the render target");
  VkMemoryAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = std::uint32_t(type);
  VkDeviceMemory raw_memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device, &allocate, nullptr, &raw_memory), "vkAllocateMemory");
  memory = MemoryHandle(raw_memory, {device});
  check(vkBindImageMemory(device, raw, raw_memory, 0), "vkBindImageMemory");
  VkImageViewCreateInfo view_info{};
  view_info.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  view_info.image = raw;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = format;
  view_info.subresourceRange = {aspect, 0, 1, 0, 1};
  VkImageView raw_view = VK_NULL_HANDLE;
  check(vkCreateImageView(device, &view_info, nullptr, &raw_view), "vkCreateImageView");
  view = ImageView(raw_view, {device});
}

}  // namespace

OffscreenTarget::OffscreenTarget(const Context& context, std::uint32_t width, std::uint32_t height)
    : context_(context), width_(width), height_(height) {
  const std::uint32_t largest = context.properties().limits.maxImageDimension2D;
  if (width < 1 || height < 1 || width > largest || height > largest)
    throw Error("vulkan", "offscreen target",
                "image size " + std::to_string(width) + "x" + std::to_string(height) + " outside 1.." +
                    std::to_string(largest));
  colour_format_ = first_supported(context.physical_device(), {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM},
                                   VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT);
  depth_format_ = first_supported(
      context.physical_device(),
      {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D16_UNORM, VK_FORMAT_D32_SFLOAT_S8_UINT},
      VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT);
  if (colour_format_ == VK_FORMAT_UNDEFINED || depth_format_ == VK_FORMAT_UNDEFINED)
    throw Error("vulkan", "offscreen target", "the device supports none of the colour or depth formats Kinema renders to");

  make_image(context, width, height, colour_format_,
             VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT,
             colour_image_, colour_memory_, colour_view_);
  make_image(context, width, height, depth_format_, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
             VK_IMAGE_ASPECT_DEPTH_BIT, depth_image_, depth_memory_, depth_view_);

  VkAttachmentDescription attachments[2] = {};
  attachments[0].format = colour_format_;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  attachments[1].format = depth_format_;
  attachments[1].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  const VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &colour_ref;
  subpass.pDepthStencilAttachment = &depth_ref;
  // Writes of earlier passes over the same images finish before ours; ours finish before the copy.
  VkSubpassDependency dependencies[2] = {};
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                 VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                 VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dependencies[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT;
  dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo pass_info{};
  pass_info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  pass_info.attachmentCount = 2;
  pass_info.pAttachments = attachments;
  pass_info.subpassCount = 1;
  pass_info.pSubpasses = &subpass;
  pass_info.dependencyCount = 2;
  pass_info.pDependencies = dependencies;
  VkDevice device = context.device();
  VkRenderPass pass = VK_NULL_HANDLE;
  check(vkCreateRenderPass(device, &pass_info, nullptr, &pass), "vkCreateRenderPass");
  render_pass_ = RenderPass(pass, {device});

  const VkImageView views[2] = {colour_view_.get(), depth_view_.get()};
  VkFramebufferCreateInfo framebuffer_info{};
  framebuffer_info.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
  framebuffer_info.renderPass = pass;
  framebuffer_info.attachmentCount = 2;
  framebuffer_info.pAttachments = views;
  framebuffer_info.width = width;
  framebuffer_info.height = height;
  framebuffer_info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  check(vkCreateFramebuffer(device, &framebuffer_info, nullptr, &framebuffer), "vkCreateFramebuffer");
  framebuffer_ = Framebuffer(framebuffer, {device});

  readback_ = Buffer(context, VkDeviceSize(width) * height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     Placement::HostVisible);
}

void OffscreenTarget::begin(VkCommandBuffer cmd, const glm::vec4& clear_colour) const {
  VkClearValue clears[2];
  clears[0].color = {{clear_colour.r, clear_colour.g, clear_colour.b, clear_colour.a}};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  info.renderPass = render_pass_.get();
  info.framebuffer = framebuffer_.get();
  info.renderArea = {{0, 0}, {width_, height_}};
  info.clearValueCount = 2;
  info.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &info, VK_SUBPASS_CONTENTS_INLINE);
}

void OffscreenTarget::end(VkCommandBuffer cmd) const {
  vkCmdEndRenderPass(cmd);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {width_, height_, 1};
  vkCmdCopyImageToBuffer(cmd, colour_image_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), 1, &region);
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0, nullptr, 0,
                       nullptr);
}

Image OffscreenTarget::read_back() const {
  Image image;
  image.width = width_;
  image.height = height_;
  image.rgba.resize(std::size_t(width_) * height_ * 4);
  readback_.download(image.rgba.data(), image.rgba.size());
  if (colour_format_ == VK_FORMAT_B8G8R8A8_UNORM)
    for (std::size_t p = 0; p < image.rgba.size(); p += 4) std::swap(image.rgba[p], image.rgba[p + 2]);
  return image;
}

std::string encode_png(const Image& image) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, int(image.width), int(image.height), 4, image.rgba.data(),
                              int(image.width * 4)))
    throw Error("png", "", "the image could not be encoded");
  return bytes;
}

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, encode_png(image)); }

}  // namespace kinema::gpu

#include "kinema/gpu/offscreen_target.h"

#include "kinema/gpu/render_pass.h"
#include "kinema/offline/encode_png.h"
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

  colour_ = make_attachment(context, {width, height}, colour_format_,
                            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  depth_ = make_attachment(context, {width, height}, depth_format_, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);

  // Writes of earlier passes over the same images finish before ours; ours finish before the copy.
  std::vector<VkSubpassDependency> dependencies(2);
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
  VkDevice device = context.device();
  render_pass_ = colour_depth_render_pass(device, colour_format_, depth_format_,
                                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dependencies);

  const VkImageView views[2] = {colour_.view.get(), depth_.view.get()};
  VkFramebufferCreateInfo framebuffer_info{};
  framebuffer_info.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
  framebuffer_info.renderPass = render_pass_.get();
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
  vkCmdCopyImageToBuffer(cmd, colour_.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), 1, &region);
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

std::string encode_png(const Image& image) { return kinema::encode_png(int(image.width), int(image.height), image.rgba); }

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, encode_png(image)); }

}  // namespace kinema::gpu

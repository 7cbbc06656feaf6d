#pragma once
// A headless colour + depth render target with its own classic render pass,
// and reading its pixels back.
//
// Formats are chosen among those the device supports for optimal-tiling
// attachments that can be copied: colour R8G8B8A8_UNORM or B8G8R8A8_UNORM
// (read_back() returns RGBA either way), depth D32_SFLOAT, D24_UNORM_S8_UINT,
// D16_UNORM or D32_SFLOAT_S8_UINT.
//
// Use, in one command buffer: begin(cmd, clear) ... draw ... end(cmd); submit,
// wait, then read_back(). end() copies the colour image to a host buffer.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "kinema/gpu/attachment.h"
#include "kinema/gpu/buffer.h"
#include "kinema/gpu/context.h"

namespace kinema::gpu {

struct Image {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width·height·4 bytes, rows top to bottom
};

class OffscreenTarget {
 public:
  // width, height in [1, maxImageDimension2D]; else kinema::Error.
  OffscreenTarget(const Context& context, std::uint32_t width, std::uint32_t height);

  VkRenderPass render_pass() const { return render_pass_.get(); }
  VkExtent2D extent() const { return {width_, height_}; }
  VkFormat colour_format() const { return colour_format_; }
  VkFormat depth_format() const { return depth_format_; }

  void begin(VkCommandBuffer cmd, const glm::vec4& clear_colour) const;
  void end(VkCommandBuffer cmd) const;
  Image read_back() const;

 private:
  const Context& context_;
  std::uint32_t width_, height_;
  VkFormat colour_format_ = VK_FORMAT_UNDEFINED, depth_format_ = VK_FORMAT_UNDEFINED;
  Attachment colour_, depth_;
  RenderPass render_pass_;
  Framebuffer framebuffer_;
  Buffer readback_;
};

// PNG bytes of an image (stb_image_write).
std::string encode_png(const Image& image);
// Writes the PNG whole or not at all (temporary file + rename); kinema::Error on failure.
void write_png(const std::string& path, const Image& image);

}  // namespace kinema::gpu

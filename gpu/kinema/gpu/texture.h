#pragma once
// A kinema::Texture on the GPU: an sRGB image with its mip chain and the
// sampler the glTF file pairs it with, ready to bind as a combined image
// sampler in fragment shaders.
//
// Inputs:
//   context  device, queue and memory types
//   texture  decoded RGBA8 pixels (sRGB-encoded colour) and sampler modes
// Outputs:
//   view(), sampler()  for a descriptor; the image is in
//                      SHADER_READ_ONLY_OPTIMAL layout once the constructor returns
// Format: VK_FORMAT_R8G8B8A8_SRGB, so sampling decodes to linear colour. The
// device's support is queried (sampled image, transfer destination, and linear
// filtering when the sampler filters linearly); without it, or for a texture
// with no pixels or a pixel count that does not match its size, the
// constructor throws kinema::Error("vulkan", "texture", ...).
// Mipmaps (when texture.mipmaps): every level down to 1×1, each a 2×2 box
// filter of the one above in linear light (edge texels repeated for odd sizes),
// made on the CPU so every device gets the same chain.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "kinema/gpu/context.h"
#include "kinema/gpu/handle.h"
#include "kinema/runtime/material.h"

namespace kinema::gpu {

// The mip chain of an RGBA8 sRGB image: level 0 is the image itself.
struct MipLevel {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};
std::vector<MipLevel> mip_chain(const Texture& texture);

class GpuTexture {
 public:
  GpuTexture(const Context& context, const Texture& texture);

  VkImageView view() const { return view_.get(); }
  VkSampler sampler() const { return sampler_.get(); }
  std::uint32_t levels() const { return levels_; }

 private:
  std::uint32_t levels_ = 0;
  // In creation order, so that destruction undoes it in reverse.
  ImageHandle image_;
  MemoryHandle memory_;
  ImageView view_;
  Sampler sampler_;
};

}  // namespace kinema::gpu

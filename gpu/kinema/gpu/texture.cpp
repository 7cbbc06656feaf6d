#include "kinema/gpu/texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "kinema/gpu/buffer.h"
#include "kinema/gpu/image_barrier.h"
#include "kinema/runtime/error.h"

namespace kinema::gpu {

namespace {

constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_SRGB;

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

VkSamplerAddressMode address_mode(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    case TextureWrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case TextureWrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  }
  return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

VkFilter filter(TextureFilter f) { return f == TextureFilter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR; }

}  // namespace

std::vector<MipLevel> mip_chain(const Texture& texture) {
  std::vector<MipLevel> levels(1);
  levels[0] = {std::uint32_t(texture.width), std::uint32_t(texture.height), texture.rgba()};
  if (!texture.mipmaps) return levels;
  std::array<double, 256> linear;
  for (int v = 0; v < 256; ++v) linear[v] = srgb_to_linear(v / 255.0);
  while (levels.back().width > 1 || levels.back().height > 1) {
    const MipLevel& above = levels.back();
    MipLevel next{std::max(1u, above.width / 2), std::max(1u, above.height / 2), {}};
    next.rgba.resize(std::size_t(next.width) * next.height * 4);
    for (std::uint32_t y = 0; y < next.height; ++y)
      for (std::uint32_t x = 0; x < next.width; ++x) {
        double sum[4] = {0, 0, 0, 0};
        for (std::uint32_t dy = 0; dy < 2; ++dy)
          for (std::uint32_t dx = 0; dx < 2; ++dx) {
            const std::uint32_t sx = std::min(2 * x + dx, above.width - 1), sy = std::min(2 * y + dy, above.height - 1);
            const std::uint8_t* p = &above.rgba[(std::size_t(sy) * above.width + sx) * 4];
            for (int c = 0; c < 3; ++c) sum[c] += linear[p[c]];
            sum[3] += p[3] / 255.0;
          }
        std::uint8_t* out = &next.rgba[(std::size_t(y) * next.width + x) * 4];
        for (int c = 0; c < 4; ++c) {
          const double v = c < 3 ? linear_to_srgb(sum[c] / 4) : sum[c] / 4;
          out[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
        }
      }
    levels.push_back(std::move(next));
  }
  return levels;
}

GpuTexture::GpuTexture(const Context& context, const Texture& texture) {
  if (texture.width < 1 || texture.height < 1 ||
      texture.rgba().size() != std::size_t(texture.width) * std::size_t(texture.height) * 4)
    throw Error("vulkan", "texture", "has no pixels, or not width × height × 4 bytes of them");
  const bool linear_filter = texture.mag_filter == TextureFilter::Linear || texture.min_filter == TextureFilter::Linear ||
                             (texture.mipmaps && texture.mipmap_filter == TextureFilter::Linear);
  VkFormatFeatureFlags needed = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if (linear_filter) needed |= VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  VkFormatProperties properties;
  vkGetPhysicalDeviceFormatProperties(context.physical_device(), kFormat, &properties);
  if ((properties.optimalTilingFeatures & needed) != needed)
    throw Error("vulkan", "texture",
                std::string("the device cannot sample R8G8B8A8_SRGB images") + (linear_filter ? " with linear filtering" : ""));
  const std::uint32_t side_limit = context.properties().limits.maxImageDimension2D;
  if (std::uint32_t(texture.width) > side_limit || std::uint32_t(texture.height) > side_limit)
    throw Error("vulkan", "texture", std::to_string(texture.width) + "×" + std::to_string(texture.height) +
                                         " is larger than the device's " + std::to_string(side_limit) + " pixels a side");

  const std::vector<MipLevel> chain = mip_chain(texture);
  levels_ = std::uint32_t(chain.size());
  VkDevice device = context.device();
  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = kFormat;
  info.extent = {std::uint32_t(texture.width), std::uint32_t(texture.height), 1};
  info.mipLevels = levels_;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image = VK_NULL_HANDLE;
  check(vkCreateImage(device, &info, nullptr, &image), "vkCreateImage");
  image_ = ImageHandle(image, {device});

  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, image, &requirements);
  int type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type < 0) type = context.find_memory_type(requirements.memoryTypeBits, 0);
  if (type < 0) throw Error("vulkan", "texture", "no memory type fits the image");
  VkMemoryAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = std::uint32_t(type);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device, &allocate, nullptr, &memory), "vkAllocateMemory");
  memory_ = MemoryHandle(memory, {device});
  check(vkBindImageMemory(device, image, memory, 0), "vkBindImageMemory");

  // Every level through one staging buffer, then ready for the fragment shader.
  VkDeviceSize bytes = 0;
  std::vector<VkBufferImageCopy> copies;
  for (std::uint32_t level = 0; level < levels_; ++level) {
    VkBufferImageCopy copy{};
    copy.bufferOffset = bytes;
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
    copy.imageExtent = {chain[level].width, chain[level].height, 1};
    copies.push_back(copy);
    bytes += chain[level].rgba.size();
  }
  Buffer staging(context, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Placement::HostVisible);
  for (std::uint32_t level = 0; level < levels_; ++level)
    staging.upload(chain[level].rgba.data(), chain[level].rgba.size(), copies[level].bufferOffset);
  context.submit_and_wait([&](VkCommandBuffer cmd) {
    record_image_barrier(cmd, image, levels_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    vkCmdCopyBufferToImage(cmd, staging.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, levels_, copies.data());
    record_image_barrier(cmd, image, levels_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  });

  VkImageViewCreateInfo view{};
  view.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  view.image = image;
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = kFormat;
  view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels_, 0, 1};
  VkImageView image_view = VK_NULL_HANDLE;
  check(vkCreateImageView(device, &view, nullptr, &image_view), "vkCreateImageView");
  view_ = ImageView(image_view, {device});

  VkSamplerCreateInfo sampler{};
  sampler.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO;
  sampler.magFilter = filter(texture.mag_filter);
  sampler.minFilter = filter(texture.min_filter);
  sampler.mipmapMode =
      texture.mipmap_filter == TextureFilter::Nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
  sampler.addressModeU = address_mode(texture.wrap_s);
  sampler.addressModeV = address_mode(texture.wrap_t);
  sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  sampler.minLod = 0.0f;
  sampler.maxLod = float(levels_ - 1);  // 0 without mipmaps: level 0 only
  VkSampler handle = VK_NULL_HANDLE;
  check(vkCreateSampler(device, &sampler, nullptr, &handle), "vkCreateSampler");
  sampler_ = Sampler(handle, {device});
}

}  // namespace kinema::gpu

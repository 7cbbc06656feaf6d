#pragma once
// Records one layout transition of a colour image's first `levels` mip levels
// (one array layer), with the access and stage masks given. Textures use it
// for their uploads, the editor for copying a presented image out.
//
// Inputs:
//   cmd         the command buffer being recorded
//   image       the colour image
//   levels      mip levels from 0
//   from, to    the old and new layouts
//   src_access, dst_access  what must finish before, and what waits after
//   src_stage, dst_stage    the pipeline stages of those accesses
#include <vulkan/vulkan.h>

#include <cstdint>

namespace kinema::gpu {

void record_image_barrier(VkCommandBuffer cmd, VkImage image, std::uint32_t levels, VkImageLayout from, VkImageLayout to,
                          VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src_stage,
                          VkPipelineStageFlags dst_stage);

}  // namespace kinema::gpu

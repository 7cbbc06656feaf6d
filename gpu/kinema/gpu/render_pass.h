#pragma once
// A classic render pass with one subpass drawing into one colour and one
// depth attachment, both cleared on load; colour is stored, depth is not.
// The offscreen target and the editor's swapchain differ only in where the
// colour image goes next and in what they must wait for, so that is what
// the caller passes.
//
// Inputs:
//   device               the logical device
//   colour_format        attachment 0's format
//   depth_format         attachment 1's format
//   colour_final_layout  attachment 0's layout after the pass
//                        (TRANSFER_SRC_OPTIMAL to copy it out, PRESENT_SRC_KHR)
//   dependencies         #dependencies subpass dependencies, as given
// Outputs:
//   the render pass (depth ends in DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
// Throws kinema::Error("vulkan", "vkCreateRenderPass", ...) when creation fails.
#include <vulkan/vulkan.h>

#include <vector>

#include "kinema/gpu/handle.h"

namespace kinema::gpu {

RenderPass colour_depth_render_pass(VkDevice device, VkFormat colour_format, VkFormat depth_format,
                                    VkImageLayout colour_final_layout,
                                    const std::vector<VkSubpassDependency>& dependencies);

}  // namespace kinema::gpu

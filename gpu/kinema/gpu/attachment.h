#pragma once
// A 2D image with its own memory and a view over all of it, to render into:
// the offscreen target's colour and depth images, the window's depth buffer.
//
// Inputs:
//   context  device and memory types
//   extent   width × height in pixels, each ≥ 1
//   format   colour or depth format; the view's aspect follows it (depth,
//            depth + stencil for combined formats, else colour)
//   usage    e.g. COLOR_ATTACHMENT | TRANSFER_SRC, DEPTH_STENCIL_ATTACHMENT
// Outputs:
//   an Attachment: one mip level, one layer, one sample, optimal tiling,
//   initial layout UNDEFINED, in device-local memory where a device-local type
//   fits, else in any type that fits.
// Throws kinema::Error("vulkan", ...) when a call fails or no memory type fits.
#include <vulkan/vulkan.h>

#include "kinema/gpu/context.h"
#include "kinema/gpu/handle.h"

namespace kinema::gpu {

struct Attachment {
  // In creation order, so that destruction undoes it in reverse.
  ImageHandle image;
  MemoryHandle memory;
  ImageView view;
};

Attachment make_attachment(const Context& context, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage);

// A 2D view over one mip level and one layer of `image` (also images the
// swapchain owns), with the aspect that `format` implies.
ImageView make_image_view(VkDevice device, VkImage image, VkFormat format);

}  // namespace kinema::gpu

#include "editor/swapchain.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>

#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

VkFormat first_depth_format(VkPhysicalDevice device) {
  for (VkFormat format : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_D16_UNORM}) {
    VkFormatProperties properties;
    vkGetPhysicalDeviceFormatProperties(device, format, &properties);
    if (properties.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) return format;
  }
  throw Error("vulkan", "swapchain", "the device has no depth format to render with");
}

gpu::ImageView make_view(VkDevice device, VkImage image, VkFormat format, VkImageAspectFlags aspect) {
  VkImageViewCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  info.image = image;
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = format;
  info.subresourceRange = {aspect, 0, 1, 0, 1};
  VkImageView view;
  gpu::check(vkCreateImageView(device, &info, nullptr, &view), "vkCreateImageView");
  return gpu::ImageView(view, {device});
}

}  // namespace

Semaphore make_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  VkSemaphore semaphore;
  gpu::check(vkCreateSemaphore(device, &info, nullptr, &semaphore), "vkCreateSemaphore");
  return Semaphore(semaphore, {device});
}

Swapchain::Swapchain(const gpu::Context& context, GLFWwindow* window, bool low_latency)
    : context_(context), window_(window), low_latency_(low_latency) {
  VkPhysicalDevice physical = context.physical_device();
  VkSurfaceKHR surface = context.surface();
  std::uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data());
  for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
    for (const VkSurfaceFormatKHR& f : formats)
      if (colour_format_ == VK_FORMAT_UNDEFINED && f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        colour_format_ = f.format;
        colour_space_ = f.colorSpace;
      }
  if (colour_format_ == VK_FORMAT_UNDEFINED) {
    if (formats.empty()) throw Error("vulkan", "swapchain", "the window surface offers no formats");
    colour_format_ = formats[0].format;
    colour_space_ = formats[0].colorSpace;
  }
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, nullptr);
  std::vector<VkPresentModeKHR> modes(count);
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, modes.data());
  if (low_latency_)
    for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
      if (present_mode_ == VK_PRESENT_MODE_FIFO_KHR && std::count(modes.begin(), modes.end(), wanted)) present_mode_ = wanted;
  depth_format_ = first_depth_format(physical);

  VkAttachmentDescription attachments[2]{};
  attachments[0].format = colour_format_;
  attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
  attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  attachments[0].finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  attachments[1] = attachments[0];
  attachments[1].format = depth_format_;
  attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  const VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  const VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &colour_ref;
  subpass.pDepthStencilAttachment = &depth_ref;
  // The acquire semaphore is waited on at colour output; depth is reused each frame.
  VkSubpassDependency dependency{};
  dependency.srcSubpass = VK_SUBPASS_EXTERNAL;
  dependency.dstSubpass = 0;
  dependency.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  dependency.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dependency.srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  dependency.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  info.attachmentCount = 2;
  info.pAttachments = attachments;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 1;
  info.pDependencies = &dependency;
  VkRenderPass pass;
  gpu::check(vkCreateRenderPass(context.device(), &info, nullptr, &pass), "vkCreateRenderPass");
  render_pass_ = gpu::RenderPass(pass, {context.device()});
  recreate();
}

bool Swapchain::recreate() {
  VkDevice device = context_.device();
  vkDeviceWaitIdle(device);
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  VkSurfaceCapabilitiesKHR caps;
  gpu::check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(context_.physical_device(), context_.surface(), &caps),
             "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) {
    extent.width = std::clamp(static_cast<std::uint32_t>(std::max(width, 0)), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(static_cast<std::uint32_t>(std::max(height, 0)), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  framebuffers_.clear();
  render_finished_.clear();
  depth_view_.reset();
  depth_image_.reset();
  depth_memory_.reset();
  views_.clear();
  if (width == 0 || height == 0 || extent.width == 0 || extent.height == 0) {
    swapchain_.reset();
    images_.clear();
    extent_ = {0, 0};
    return false;
  }
  extent_ = extent;
  min_image_count_ = std::max(2u, caps.minImageCount);
  std::uint32_t image_count = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) image_count = std::min(image_count, caps.maxImageCount);
  readable_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;

  VkSwapchainCreateInfoKHR info{};
  info.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
  info.surface = context_.surface();
  info.minImageCount = image_count;
  info.imageFormat = colour_format_;
  info.imageColorSpace = colour_space_;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (readable_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR) ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                                                                                          : caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  for (VkCompositeAlphaFlagBitsKHR alpha : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                            VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
    if (caps.supportedCompositeAlpha & alpha) {
      info.compositeAlpha = alpha;
      break;
    }
  info.presentMode = present_mode_;
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_.get();
  VkSwapchainKHR raw;
  gpu::check(vkCreateSwapchainKHR(device, &info, nullptr, &raw), "vkCreateSwapchainKHR");
  swapchain_ = SwapchainHandle(raw, {device});  // destroys the old one after the new one exists

  std::uint32_t count = 0;
  vkGetSwapchainImagesKHR(device, raw, &count, nullptr);
  images_.resize(count);
  vkGetSwapchainImagesKHR(device, raw, &count, images_.data());
  for (VkImage image : images_) views_.push_back(make_view(device, image, colour_format_, VK_IMAGE_ASPECT_COLOR_BIT));

  VkImageCreateInfo depth{};
  depth.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  depth.imageType = VK_IMAGE_TYPE_2D;
  depth.format = depth_format_;
  depth.extent = {extent_.width, extent_.height, 1};
  depth.mipLevels = 1;
  depth.arrayLayers = 1;
  depth.samples = VK_SAMPLE_COUNT_1_BIT;
  depth.tiling = VK_IMAGE_TILING_OPTIMAL;
  depth.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  depth.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage depth_image;
  gpu::check(vkCreateImage(device, &depth, nullptr, &depth_image), "vkCreateImage");
  depth_image_ = gpu::ImageHandle(depth_image, {device});
  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, depth_image, &requirements);
  const int type = context_.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type < 0) throw Error("vulkan", "swapchain", "no memory type for the depth buffer");
  VkMemoryAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = static_cast<std::uint32_t>(type);
  VkDeviceMemory memory;
  gpu::check(vkAllocateMemory(device, &allocate, nullptr, &memory), "vkAllocateMemory");
  depth_memory_ = gpu::MemoryHandle(memory, {device});
  gpu::check(vkBindImageMemory(device, depth_image, memory, 0), "vkBindImageMemory");
  const VkImageAspectFlags depth_aspect =
      depth_format_ == VK_FORMAT_D24_UNORM_S8_UINT ? VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT : VK_IMAGE_ASPECT_DEPTH_BIT;
  depth_view_ = make_view(device, depth_image, depth_format_, depth_aspect);

  for (std::size_t i = 0; i < images_.size(); ++i) {
    const VkImageView views[2] = {views_[i].get(), depth_view_.get()};
    VkFramebufferCreateInfo fb{};
    fb.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    fb.renderPass = render_pass_.get();
    fb.attachmentCount = 2;
    fb.pAttachments = views;
    fb.width = extent_.width;
    fb.height = extent_.height;
    fb.layers = 1;
    VkFramebuffer framebuffer;
    gpu::check(vkCreateFramebuffer(device, &fb, nullptr, &framebuffer), "vkCreateFramebuffer");
    framebuffers_.emplace_back(framebuffer, gpu::DeviceChild<VkFramebuffer, vkDestroyFramebuffer>{device});
    render_finished_.push_back(make_semaphore(device));
  }
  return true;
}

}  // namespace kinema::editor

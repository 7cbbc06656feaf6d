#include "editor/app/swapchain.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>

#include "kinema/gpu/render_pass.h"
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

  // The acquire semaphore is waited on at colour output; depth is reused each frame.
  VkSubpassDependency dependency{};
  dependency.srcSubpass = VK_SUBPASS_EXTERNAL;
  dependency.dstSubpass = 0;
  dependency.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  dependency.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dependency.srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  dependency.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  render_pass_ = gpu::colour_depth_render_pass(context.device(), colour_format_, depth_format_,
                                               VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, {dependency});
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
  depth_ = gpu::Attachment();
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
  for (VkImage image : images_) views_.push_back(gpu::make_image_view(device, image, colour_format_));

  depth_ = gpu::make_attachment(context_, extent_, depth_format_, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);

  for (std::size_t i = 0; i < images_.size(); ++i) {
    const VkImageView views[2] = {views_[i].get(), depth_.view.get()};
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

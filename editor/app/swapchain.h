#pragma once
// The window's swapchain with its depth buffer, classic render pass (colour +
// depth, one subpass; Dear ImGui 1.86's Vulkan backend needs one) and
// framebuffers.
//
// The surface format and present mode are chosen from what the surface offers:
// B8G8R8A8_UNORM / R8G8B8A8_UNORM (lavapipe offers BGRA only), FIFO unless
// `low_latency` asks for MAILBOX or IMMEDIATE where offered. recreate() follows
// the window's framebuffer size (after a resize or VK_ERROR_OUT_OF_DATE_KHR);
// a minimised window (0 × 0) has no swapchain until it is restored. The render
// pass survives recreation so pipelines built against it stay valid.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "kinema/gpu/attachment.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/handle.h"

struct GLFWwindow;

namespace kinema::editor {

using Semaphore = gpu::Handle<VkSemaphore, gpu::DeviceChild<VkSemaphore, vkDestroySemaphore>>;
using SwapchainHandle = gpu::Handle<VkSwapchainKHR, gpu::DeviceChild<VkSwapchainKHR, vkDestroySwapchainKHR>>;

class Swapchain {
 public:
  Swapchain(const gpu::Context& context, GLFWwindow* window, bool low_latency);
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Returns false while the window has no area (minimised); waits for the device to idle.
  bool recreate();
  bool valid() const { return static_cast<bool>(swapchain_); }

  VkSwapchainKHR get() const { return swapchain_.get(); }
  VkRenderPass render_pass() const { return render_pass_.get(); }
  VkExtent2D extent() const { return extent_; }
  VkFormat colour_format() const { return colour_format_; }
  VkPresentModeKHR present_mode() const { return present_mode_; }
  std::uint32_t min_image_count() const { return min_image_count_; }
  std::uint32_t image_count() const { return static_cast<std::uint32_t>(images_.size()); }
  VkImage image(std::uint32_t i) const { return images_[i]; }
  VkFramebuffer framebuffer(std::uint32_t i) const { return framebuffers_[i].get(); }
  // Signalled when image i's rendering is done; presentation waits on it.
  VkSemaphore render_finished(std::uint32_t i) const { return render_finished_[i].get(); }
  // True when the images can be copied out (screenshots).
  bool readable() const { return readable_; }

 private:
  const gpu::Context& context_;
  GLFWwindow* window_;
  bool low_latency_;
  VkFormat colour_format_ = VK_FORMAT_UNDEFINED, depth_format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR colour_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  VkExtent2D extent_{0, 0};
  std::uint32_t min_image_count_ = 2;
  bool readable_ = false;
  gpu::RenderPass render_pass_;
  // Destroyed in reverse: framebuffers, depth, views, then the swapchain.
  SwapchainHandle swapchain_;
  std::vector<VkImage> images_;  // owned by the swapchain
  std::vector<gpu::ImageView> views_;
  gpu::Attachment depth_;
  std::vector<gpu::Framebuffer> framebuffers_;
  std::vector<Semaphore> render_finished_;
};

// A new binary semaphore.
Semaphore make_semaphore(VkDevice device);

}  // namespace kinema::editor

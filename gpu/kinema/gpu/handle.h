#pragma once
// Ownership of Vulkan handles: a move-only Handle<T, Deleter> destroys its
// handle exactly once, when it goes out of scope or is reset. Every Vulkan
// object Kinema creates lives in one of these, so destruction order is the
// reverse of declaration order and nothing is destroyed by hand.
//
//   Handle<VkBuffer, DeviceChild<VkBuffer, vkDestroyBuffer>> buffer(raw, {device});
#include <vulkan/vulkan.h>

#include <utility>

namespace kinema::gpu {

template <typename T, typename Deleter>
class Handle {
 public:
  Handle() = default;
  Handle(T handle, Deleter deleter) : handle_(handle), deleter_(deleter) {}
  ~Handle() { reset(); }

  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept
      : handle_(std::exchange(other.handle_, T(VK_NULL_HANDLE))), deleter_(other.deleter_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, T(VK_NULL_HANDLE));
      deleter_ = other.deleter_;
    }
    return *this;
  }

  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != T(VK_NULL_HANDLE); }
  void reset() {
    if (handle_ != T(VK_NULL_HANDLE)) deleter_(handle_);
    handle_ = T(VK_NULL_HANDLE);
  }

 private:
  T handle_ = T(VK_NULL_HANDLE);
  Deleter deleter_{};
};

// Objects created from a VkDevice and destroyed with vkDestroyX(device, x, nullptr).
template <typename T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
struct DeviceChild {
  VkDevice device = VK_NULL_HANDLE;
  void operator()(T handle) const { Destroy(device, handle, nullptr); }
};

struct InstanceDeleter {
  void operator()(VkInstance instance) const { vkDestroyInstance(instance, nullptr); }
};
struct DeviceDeleter {
  void operator()(VkDevice device) const { vkDestroyDevice(device, nullptr); }
};
struct SurfaceDeleter {
  VkInstance instance = VK_NULL_HANDLE;
  void operator()(VkSurfaceKHR surface) const { vkDestroySurfaceKHR(instance, surface, nullptr); }
};
struct MessengerDeleter {
  VkInstance instance = VK_NULL_HANDLE;
  PFN_vkDestroyDebugUtilsMessengerEXT destroy = nullptr;
  void operator()(VkDebugUtilsMessengerEXT messenger) const { destroy(instance, messenger, nullptr); }
};
struct CommandBufferDeleter {
  VkDevice device = VK_NULL_HANDLE;
  VkCommandPool pool = VK_NULL_HANDLE;
  void operator()(VkCommandBuffer buffer) const { vkFreeCommandBuffers(device, pool, 1, &buffer); }
};

using Instance = Handle<VkInstance, InstanceDeleter>;
using Device = Handle<VkDevice, DeviceDeleter>;
using Surface = Handle<VkSurfaceKHR, SurfaceDeleter>;
using Messenger = Handle<VkDebugUtilsMessengerEXT, MessengerDeleter>;
using CommandBuffer = Handle<VkCommandBuffer, CommandBufferDeleter>;
using BufferHandle = Handle<VkBuffer, DeviceChild<VkBuffer, vkDestroyBuffer>>;
using MemoryHandle = Handle<VkDeviceMemory, DeviceChild<VkDeviceMemory, vkFreeMemory>>;
using ImageHandle = Handle<VkImage, DeviceChild<VkImage, vkDestroyImage>>;
using ImageView = Handle<VkImageView, DeviceChild<VkImageView, vkDestroyImageView>>;
using Sampler = Handle<VkSampler, DeviceChild<VkSampler, vkDestroySampler>>;
using CommandPool = Handle<VkCommandPool, DeviceChild<VkCommandPool, vkDestroyCommandPool>>;
using Fence = Handle<VkFence, DeviceChild<VkFence, vkDestroyFence>>;
using QueryPool = Handle<VkQueryPool, DeviceChild<VkQueryPool, vkDestroyQueryPool>>;
using ShaderModule = Handle<VkShaderModule, DeviceChild<VkShaderModule, vkDestroyShaderModule>>;
using DescriptorSetLayout =
    Handle<VkDescriptorSetLayout, DeviceChild<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>>;
using DescriptorPool = Handle<VkDescriptorPool, DeviceChild<VkDescriptorPool, vkDestroyDescriptorPool>>;
using PipelineLayout = Handle<VkPipelineLayout, DeviceChild<VkPipelineLayout, vkDestroyPipelineLayout>>;
using Pipeline = Handle<VkPipeline, DeviceChild<VkPipeline, vkDestroyPipeline>>;
using RenderPass = Handle<VkRenderPass, DeviceChild<VkRenderPass, vkDestroyRenderPass>>;
using Framebuffer = Handle<VkFramebuffer, DeviceChild<VkFramebuffer, vkDestroyFramebuffer>>;

// Throws kinema::Error("vulkan", what, "<VkResult name>") when result is not VK_SUCCESS.
void check(VkResult result, const char* what);

}  // namespace kinema::gpu

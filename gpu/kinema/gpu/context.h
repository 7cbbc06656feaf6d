#pragma once
// The Vulkan instance and logical device Kinema runs on, headless or with a
// window surface.
//
// Inputs (ContextOptions):
//   instance_extensions  extra instance extensions (the editor passes
//                        glfwGetRequiredInstanceExtensions())
//   create_surface       optional; called once with the new instance, returns
//                        the window's VkSurfaceKHR (the context then owns it),
//                        requires a graphics+present queue family and enables
//                        VK_KHR_swapchain
//   validation           force VK_LAYER_KHRONOS_validation on (tests); it is
//                        also on in debug builds and when KINEMA_VALIDATION=1,
//                        whenever the layer is installed
//   force_staging        use device-local buffers with staging copies even on
//                        unified-memory devices (tests the discrete-GPU path)
//   basic_features       enable no optional device feature, as on the most
//                        limited devices (tests the fallbacks, e.g. wireframe
//                        without fillModeNonSolid)
// Device choice: discrete, then integrated, then virtual, then CPU; the
// environment variable KINEMA_DEVICE=<substring of the name> overrides it.
// Outputs: the handles below; validation messages (warnings and errors) go to
// stderr and are counted in a counter that outlives the context, so a test can
// assert that none appeared, destruction included.
// Throws kinema::Error("vulkan", ...) when no usable device exists.
#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinema/gpu/handle.h"

namespace kinema::gpu {

struct ContextOptions {
  std::vector<std::string> instance_extensions;
  std::function<VkSurfaceKHR(VkInstance)> create_surface;
  bool validation = false;
  bool force_staging = false;
  bool basic_features = false;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_.get(); }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  VkDevice device() const { return device_.get(); }
  VkSurfaceKHR surface() const { return surface_.get(); }  // VK_NULL_HANDLE when headless
  std::uint32_t queue_family() const { return queue_family_; }  // graphics + compute (+ present)
  VkQueue queue() const { return queue_; }
  VkCommandPool command_pool() const { return command_pool_.get(); }
  const std::string& device_name() const { return device_name_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceFeatures& features() const { return enabled_features_; }
  bool validation_enabled() const { return validation_; }
  // True when buffers are placed in host-visible device memory and written directly.
  bool unified_memory() const { return unified_memory_; }
  // Nanoseconds per timestamp tick; 0 when the queue has no timestamps.
  double timestamp_period_ns() const { return timestamp_period_ns_; }

  // Validation warnings and errors seen so far; the shared counter survives the context.
  int validation_messages() const { return *messages_; }
  std::shared_ptr<const std::atomic<int>> validation_counter() const { return messages_; }

  // A memory type index with all of `properties` among the allowed `type_bits`, or -1.
  int find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags properties) const;

  // A primary command buffer from the context's pool.
  CommandBuffer allocate_command_buffer() const;
  // Records with `record`, submits, and waits for the queue to finish it.
  void submit_and_wait(const std::function<void(VkCommandBuffer)>& record) const;
  // Submits an already recorded command buffer and waits for it.
  void submit_and_wait(VkCommandBuffer cmd) const;

 private:
  std::shared_ptr<std::atomic<int>> messages_ = std::make_shared<std::atomic<int>>(0);
  bool validation_ = false;
  bool unified_memory_ = false;
  double timestamp_period_ns_ = 0.0;
  Instance instance_;
  Messenger messenger_;
  Surface surface_;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceFeatures enabled_features_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  std::string device_name_;
  std::uint32_t queue_family_ = 0;
  Device device_;
  VkQueue queue_ = VK_NULL_HANDLE;
  CommandPool command_pool_;
};

}  // namespace kinema::gpu

#include "kinema/gpu/context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "kinema/runtime/error.h"

namespace kinema::gpu {

namespace {

const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user) {
  const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  std::fprintf(stderr, "kinema: vulkan %s: %s\n", error ? "error" : "warning", data->pMessage);
  ++*static_cast<std::atomic<int>*>(user);
  return VK_FALSE;
}

bool layer_available(const char* name) {
  std::uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool validation_requested(const ContextOptions& options) {
#ifndef NDEBUG
  const bool debug_build = true;
#else
  const bool debug_build = false;
#endif
  const char* env = std::getenv("KINEMA_VALIDATION");
  return options.validation || debug_build || (env && std::string(env) == "1");
}

// Lower is preferred.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

// A queue family with graphics and compute (and present to `surface` when set), or -1.
int usable_queue_family(VkPhysicalDevice device, VkSurfaceKHR surface) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (std::uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags needed = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & needed) != needed) continue;
    if (surface != VK_NULL_HANDLE) {
      VkBool32 present = VK_FALSE;
      vkGetPhysicalDeviceSurfaceSupportKHR(device, i, surface, &present);
      if (!present) continue;
    }
    return static_cast<int>(i);
  }
  return -1;
}

bool has_device_extension(VkPhysicalDevice device, const char* name) {
  std::uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
  return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

const char* result_name(VkResult result) {
  switch (result) {
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "out of host memory";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "out of device memory";
    case VK_ERROR_INITIALIZATION_FAILED: return "initialization failed";
    case VK_ERROR_DEVICE_LOST: return "device lost";
    case VK_ERROR_LAYER_NOT_PRESENT: return "layer not present";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "extension not present";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "feature not present";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "no compatible Vulkan driver";
    case VK_ERROR_TOO_MANY_OBJECTS: return "too many objects";
    case VK_ERROR_FORMAT_NOT_SUPPORTED: return "format not supported";
    case VK_ERROR_SURFACE_LOST_KHR: return "surface lost";
    case VK_ERROR_OUT_OF_DATE_KHR: return "swapchain out of date";
    default: return "Vulkan call failed";
  }
}

}  // namespace

void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS)
    throw Error("vulkan", what, std::string(result_name(result)) + " (VkResult " + std::to_string(result) + ")");
}

Context::Context(const ContextOptions& options) {
  validation_ = validation_requested(options) && layer_available(kValidationLayer);

  std::vector<const char*> extensions;
  for (const std::string& e : options.instance_extensions) extensions.push_back(e.c_str());
  if (validation_) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  std::vector<const char*> layers;
  if (validation_) layers.push_back(kValidationLayer);

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{};

  messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = on_validation_message;
  messenger_info.pUserData = messages_.get();

  VkApplicationInfo app{};

  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "kinema";
  app.pEngineName = "kinema";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo instance_info{};
  instance_info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  instance_info.pApplicationInfo = &app;
  instance_info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  instance_info.ppEnabledExtensionNames = extensions.data();
  instance_info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  instance_info.ppEnabledLayerNames = layers.data();
  // Also reports problems in vkCreateInstance / vkDestroyInstance themselves.
  if (validation_) instance_info.pNext = &messenger_info;
  VkInstance instance = VK_NULL_HANDLE;
  check(vkCreateInstance(&instance_info, nullptr, &instance), "vkCreateInstance");
  instance_ = Instance(instance, {});

  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (!create || !destroy) throw Error("vulkan", "VK_EXT_debug_utils", "the validation messenger is missing");
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    check(create(instance, &messenger_info, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
    messenger_ = Messenger(messenger, {instance, destroy});
  }

  if (options.create_surface) {
    VkSurfaceKHR surface = options.create_surface(instance);
    if (surface == VK_NULL_HANDLE) throw Error("vulkan", "surface", "the window surface could not be created");
    surface_ = Surface(surface, {instance});
  }

  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  const char* wanted = std::getenv("KINEMA_DEVICE");
  int best_rank = 1 << 30;
  std::vector<std::string> seen;
  for (VkPhysicalDevice candidate : devices) {
    VkPhysicalDeviceProperties properties;
    vkGetPhysicalDeviceProperties(candidate, &properties);
    seen.push_back(properties.deviceName);
    if (properties.apiVersion < VK_API_VERSION_1_1) continue;
    if (wanted && *wanted && !std::strstr(properties.deviceName, wanted)) continue;
    const int family = usable_queue_family(candidate, surface_.get());
    if (family < 0) continue;
    if (surface_ && !has_device_extension(candidate, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) continue;
    const int rank = type_rank(properties.deviceType);
    if (rank < best_rank) {
      best_rank = rank;
      physical_device_ = candidate;
      properties_ = properties;
      queue_family_ = static_cast<std::uint32_t>(family);
    }
  }
  if (physical_device_ == VK_NULL_HANDLE) {
    std::string problem = "no usable Vulkan device (needs Vulkan 1.1 with a graphics+compute queue";
    if (surface_) problem += " that can present";
    problem += ")";
    if (wanted && *wanted) problem += " whose name contains KINEMA_DEVICE=\"" + std::string(wanted) + "\"";
    problem += "; devices found: ";
    if (seen.empty()) problem += "none";
    for (size_t i = 0; i < seen.size(); ++i) problem += (i ? ", " : "") + seen[i];
    throw Error("vulkan", "", problem);
  }
  device_name_ = properties_.deviceName;
  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_);

  // Unified memory: every device-local type can also be mapped coherently.
  bool any_device_local = false, all_mappable = true;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
    if (!(flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) continue;
    any_device_local = true;
    const VkMemoryPropertyFlags mappable = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if ((flags & mappable) != mappable) all_mappable = false;
  }
  unified_memory_ = any_device_local && all_mappable && !options.force_staging;

  std::uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &family_count, families.data());
  if (families[queue_family_].timestampValidBits > 0)
    timestamp_period_ns_ = properties_.limits.timestampPeriod;

  VkPhysicalDeviceFeatures available{};
  vkGetPhysicalDeviceFeatures(physical_device_, &available);
  if (!options.basic_features) enabled_features_.fillModeNonSolid = available.fillModeNonSolid;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{};
  queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  std::vector<const char*> device_extensions;
  if (surface_) device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  VkDeviceCreateInfo device_info{};
  device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.enabledExtensionCount = static_cast<std::uint32_t>(device_extensions.size());
  device_info.ppEnabledExtensionNames = device_extensions.data();
  device_info.pEnabledFeatures = &enabled_features_;
  VkDevice device = VK_NULL_HANDLE;
  check(vkCreateDevice(physical_device_, &device_info, nullptr, &device), "vkCreateDevice");
  device_ = Device(device, {});
  vkGetDeviceQueue(device, queue_family_, 0, &queue_);

  VkCommandPoolCreateInfo pool_info{};

  pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = queue_family_;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
  command_pool_ = CommandPool(pool, {device});
}

int Context::find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags properties) const {
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & properties) == properties)
      return static_cast<int>(i);
  return -1;
}

CommandBuffer Context::allocate_command_buffer() const {
  VkCommandBufferAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  info.commandPool = command_pool_.get();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_.get(), &info, &cmd), "vkAllocateCommandBuffers");
  return CommandBuffer(cmd, {device_.get(), command_pool_.get()});
}

void Context::submit_and_wait(const std::function<void(VkCommandBuffer)>& record) const {
  CommandBuffer cmd = allocate_command_buffer();
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd.get(), &begin), "vkBeginCommandBuffer");
  record(cmd.get());
  check(vkEndCommandBuffer(cmd.get()), "vkEndCommandBuffer");
  submit_and_wait(cmd.get());
}

void Context::submit_and_wait(VkCommandBuffer cmd) const {
  VkFenceCreateInfo fence_info{};
  fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VkFence raw = VK_NULL_HANDLE;
  check(vkCreateFence(device_.get(), &fence_info, nullptr, &raw), "vkCreateFence");
  Fence fence(raw, {device_.get()});
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check(vkQueueSubmit(queue_, 1, &submit, fence.get()), "vkQueueSubmit");
  check(vkWaitForFences(device_.get(), 1, &raw, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

}  // namespace kinema::gpu

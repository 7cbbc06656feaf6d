// The Vulkan context: device choice, validation counting, surface errors.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <string>

#include "kinema/gpu/context.h"
#include "kinema/gpu/handle.h"
#include "kinema/runtime/error.h"

namespace {

using kinema::gpu::Context;
using kinema::gpu::ContextOptions;

TEST(GpuContext, OpensAHeadlessDeviceWithAQueue) {
  ContextOptions options;
  options.validation = true;
  auto counter = std::shared_ptr<const std::atomic<int>>();
  {
    Context context(options);
    counter = context.validation_counter();
    EXPECT_FALSE(context.device_name().empty());
    EXPECT_NE(context.queue(), VK_NULL_HANDLE);
    EXPECT_EQ(context.surface(), VK_NULL_HANDLE);
    EXPECT_NE(context.command_pool(), VK_NULL_HANDLE);
  }
  EXPECT_EQ(*counter, 0);
}

TEST(GpuContext, UnknownDeviceNameIsAClearError) {
  setenv("KINEMA_DEVICE", "no-such-device-name", 1);
  try {
    Context context;
    ADD_FAILURE() << "a context was created on " << context.device_name();
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no usable Vulkan device"), std::string::npos) << e.what();
  }
  unsetenv("KINEMA_DEVICE");
}

TEST(GpuContext, CountsValidationMessages) {
  ContextOptions options;
  options.validation = true;
  Context context(options);
  ASSERT_TRUE(context.validation_enabled());
  // Usage 0 breaks a valid-usage rule of vkCreateBuffer; the layer must say so.
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = 16;
  info.usage = 0;
  VkBuffer raw = VK_NULL_HANDLE;
  const VkResult result = vkCreateBuffer(context.device(), &info, nullptr, &raw);
  const kinema::gpu::BufferHandle buffer(result == VK_SUCCESS ? raw : VK_NULL_HANDLE, {context.device()});
  EXPECT_GE(context.validation_messages(), 1);
}

TEST(GpuContext, ASurfaceThatCannotBeCreatedIsAClearError) {
  ContextOptions options;
  options.validation = true;
  VkInstance seen = VK_NULL_HANDLE;
  options.create_surface = [&](VkInstance instance) {
    seen = instance;
    return VkSurfaceKHR(VK_NULL_HANDLE);
  };
  try {
    Context context(options);
    ADD_FAILURE() << "a context was created without its surface";
  } catch (const kinema::Error& e) {
    EXPECT_NE(std::string(e.what()).find("window surface could not be created"), std::string::npos) << e.what();
  }
  EXPECT_NE(seen, VK_NULL_HANDLE) << "the callback gets the new instance";
}

}  // namespace

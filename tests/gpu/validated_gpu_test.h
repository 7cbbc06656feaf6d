#pragma once
// The GPU tests' fixture: a Vulkan context with the validation layer on,
// whose every message fails the test at tear-down.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <atomic>
#include <memory>

#include "kinema/gpu/context.h"

namespace kinema_test {

// The Vulkan loader unloads lavapipe when the last instance goes away, before
// LeakSanitizer scans memory at exit: the driver's caches, still referenced
// from its own globals, would then be reported as leaks of an unknown module.
// Pinning the driver in memory keeps those references visible.
inline const bool kPinnedLavapipe = dlopen("libvulkan_lvp.so", RTLD_NOW | RTLD_NODELETE) != nullptr;

class ValidatedGpuTest : public ::testing::Test {
 protected:
  void SetUp() override { start_context(); }
  void TearDown() override {
    context.reset();
    if (counter) {  // a test skipped before its context was made has nothing to check
      EXPECT_EQ(*counter, 0) << "the validation layer reported problems (see stderr)";
    }
  }
  void start_context() {
    kinema::gpu::ContextOptions options;
    options.validation = true;
    context = std::make_unique<kinema::gpu::Context>(options);
    counter = context->validation_counter();
    ASSERT_TRUE(context->validation_enabled()) << "VK_LAYER_KHRONOS_validation is not installed";
  }
  std::unique_ptr<kinema::gpu::Context> context;
  std::shared_ptr<const std::atomic<int>> counter;
};

}  // namespace kinema_test

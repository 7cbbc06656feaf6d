#pragma once
// A Vulkan buffer with its own memory.
//
// Placement:
//   DeviceLocal  GPU memory. On unified-memory devices (lavapipe, most
//                integrated GPUs: every device-local type is host-visible)
//                it is mapped and written directly; elsewhere upload() and
//                download() go through a temporary staging buffer.
//   HostVisible  always mapped, host-coherent: per-frame data (palettes,
//                overlays) written by the CPU every frame.
// Inputs: the context, the size in bytes (> 0), the usage flags.
// Throws kinema::Error("vulkan", ...) when no suitable memory type exists.
#include <vulkan/vulkan.h>

#include <cstddef>

#include "kinema/gpu/context.h"

namespace kinema::gpu {

enum class Placement { DeviceLocal, HostVisible };

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, Placement placement);

  VkBuffer get() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  bool mapped() const { return mapped_ != nullptr; }
  void* data() const { return mapped_; }  // null unless mapped()

  // Copies `bytes` bytes into / out of the buffer at `offset` (waits for a
  // staging copy when the buffer is not mapped).
  void upload(const void* source, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download(void* destination, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

 private:
  const Context* context_ = nullptr;
  VkDeviceSize size_ = 0;
  BufferHandle buffer_;
  MemoryHandle memory_;
  void* mapped_ = nullptr;  // unmapped implicitly when the memory is freed
};

}  // namespace kinema::gpu

#include "kinema/gpu/buffer.h"

#include <cstring>

#include "kinema/runtime/error.h"

namespace kinema::gpu {

namespace {

const VkMemoryPropertyFlags kMappable = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

}  // namespace

Buffer::Buffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, Placement placement)
    : context_(&context), size_(size) {
  if (size == 0) throw Error("vulkan", "buffer", "a buffer of zero bytes was requested");
  const bool staged = placement == Placement::DeviceLocal && !context.unified_memory();
  if (staged) usage |= VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VkDevice device = context.device();
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(device, &info, nullptr, &buffer), "vkCreateBuffer");
  buffer_ = BufferHandle(buffer, {device});

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device, buffer, &requirements);
  int type = -1;
  if (placement == Placement::HostVisible) {
    type = context.find_memory_type(requirements.memoryTypeBits, kMappable);
  } else if (context.unified_memory()) {
    type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | kMappable);
  } else {
    type = context.find_memory_type(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  }
  if (type < 0) throw Error("vulkan", "buffer", "no memory type fits a buffer of " + std::to_string(size) + " bytes");
  VkMemoryAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = static_cast<std::uint32_t>(type);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device, &allocate, nullptr, &memory), "vkAllocateMemory");
  memory_ = MemoryHandle(memory, {device});
  check(vkBindBufferMemory(device, buffer, memory, 0), "vkBindBufferMemory");
  if (!staged) check(vkMapMemory(device, memory, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
}

void Buffer::upload(const void* source, VkDeviceSize bytes, VkDeviceSize offset) {
  if (offset + bytes > size_) throw Error("vulkan", "buffer upload", "write past the end of the buffer");
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(static_cast<char*>(mapped_) + offset, source, bytes);
    return;
  }
  Buffer staging(*context_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Placement::HostVisible);
  std::memcpy(staging.data(), source, bytes);
  context_->submit_and_wait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.get(), buffer_.get(), 1, &region);
  });
}

void Buffer::download(void* destination, VkDeviceSize bytes, VkDeviceSize offset) const {
  if (offset + bytes > size_) throw Error("vulkan", "buffer download", "read past the end of the buffer");
  if (bytes == 0) return;
  if (mapped_) {
    std::memcpy(destination, static_cast<const char*>(mapped_) + offset, bytes);
    return;
  }
  Buffer staging(*context_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, Placement::HostVisible);
  context_->submit_and_wait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cmd, buffer_.get(), staging.get(), 1, &region);
  });
  std::memcpy(destination, staging.data(), bytes);
}

}  // namespace kinema::gpu

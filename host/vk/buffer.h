// Storage buffers. Device-local memory is preferred; where it is also host
// visible (lavapipe, integrated GPUs) it is mapped, otherwise uploads and
// readbacks go through a temporary staging buffer.
#pragma once
#include <cstddef>
#include <deque>
#include <vector>
#include <vulkan/vulkan.h>

#include "vk/context.h"

namespace vks {

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // non-null when the memory is host visible
};

// Sizes of 0 are rounded up to 4 bytes so that every binding is valid.
// `what` names it in the error when it is larger than one storage buffer
// binding, or, `windowed` (bound in windows of at most one binding each),
// larger than the device allocates at once.
Buffer create_buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags extra_usage = 0, const char* what = "a buffer",
                     bool windowed = false);
void destroy_buffer(Context& ctx, Buffer& b);

void upload(Context& ctx, Buffer& b, const void* data, size_t bytes);
void download(Context& ctx, const Buffer& b, void* data, size_t bytes);

template <class T>
void upload(Context& ctx, Buffer& b, const std::vector<T>& v) {
  upload(ctx, b, v.data(), v.size() * sizeof(T));
}

// Owns a set of buffers for one frame and frees them on scope exit.
struct BufferSet {
  Context& ctx;
  std::deque<Buffer> buffers;  // a deque keeps references stable
  explicit BufferSet(Context& c) : ctx(c) {}
  ~BufferSet() {
    for (auto& b : buffers) destroy_buffer(ctx, b);
  }
  Buffer& add(VkDeviceSize size, VkBufferUsageFlags extra_usage = 0, const char* what = "a buffer",
              bool windowed = false) {
    return buffers.emplace_back(create_buffer(ctx, size, extra_usage, what, windowed));
  }
};

}  // namespace vks

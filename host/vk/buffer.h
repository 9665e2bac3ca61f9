// Storage buffers. Device-local memory is preferred; where it is also host
// visible (lavapipe, integrated GPUs) it is mapped, otherwise uploads and
// readbacks go through a temporary staging buffer.
#pragma once
#include <cstddef>
#include <deque>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <span>
#include <utility>
#include <vector>
#include <vulkan/vulkan.h>

#include "vk/context.h"
#include "shaders/shared/bridge.h"

namespace vks {

// A view of [offset, offset + size) as texels of 1, 2 or 4 32-bit words, for
// kernels that read a buffer as a usamplerBuffer (KernelSpec::texel_bindings).
struct TexelView {
  VkDeviceSize offset, size;
  uint32_t words;
  VkBufferView view;
};

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  VkBufferUsageFlags extra_usage = 0;    // create_buffer's, to match a buffer for reuse
  void* mapped = nullptr;                // non-null when the memory is host visible
  mutable std::vector<TexelView> views;  // a cache: made on first use, freed with the buffer
};

// The descriptor type of `binding` in a TEXEL_BINDING mask (texel_words, bridge.h).
inline VkDescriptorType descriptor_type(uint64_t texel_bindings, uint32_t binding) {
  return texel_words(texel_bindings, binding) ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                              : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

// The R32/RG32/RGBA32_UINT view (`words` per texel) of the window
// [offset, offset + size) of `b`, made once.
VkBufferView texel_view(Context& ctx, const Buffer& b, VkDeviceSize offset, VkDeviceSize size, uint32_t words);

// Sizes below 16 bytes are rounded up to 16 so that every binding (and texel view) is valid.
// `what` names it in the error when it is larger than one storage buffer
// binding, or, `windowed` (bound in windows of at most one binding each),
// larger than the device allocates at once.
Buffer create_buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags extra_usage = 0, const char* what = "a buffer",
                     bool windowed = false);
void destroy_buffer(Context& ctx, Buffer& b);

void upload(Context& ctx, Buffer& b, const void* data, size_t bytes);
void download(Context& ctx, const Buffer& b, void* data, size_t bytes);

// On a CPU device of up to kShareThreads threads, every core reads the
// first `bytes` of each buffer once, a byte per cache line, before the
// kernels do (elsewhere nothing). The host has just written each part on one
// core; where the cores do not share their caches (these 2-core virtual
// machines, some of the time), the kernels' scattered reads of another
// core's lines each wait on a remote miss, and this sequential pass is
// cheaper than those: a 1080p bunny frame through the API took 0.91 of the
// time in one phase of the machine, the same in another. Not measured on
// more cores, where every core would read the whole: left out there.
constexpr size_t kShareThreads = 8;
void share_with_every_core(const Context& ctx, std::initializer_list<std::pair<const Buffer*, size_t>> parts);

template <class T>
void upload(Context& ctx, Buffer& b, std::span<const T> v) {
  upload(ctx, b, v.data(), v.size_bytes());
}
template <class T>
void upload(Context& ctx, Buffer& b, const std::vector<T>& v) {
  upload(ctx, b, v.data(), v.size() * sizeof(T));
}

// The buffers a finished frame gave back, for the next frame to take where
// it needs the same size and usage: a render loop's frames then allocate
// nothing, and touch no fresh pages (on lavapipe a page fault on new memory
// costs more than filling it). Contents are undefined, as Vulkan's are.
// A buffer may come back from any thread (an image handed to a caller comes
// back when the caller lets go of it), so the list is locked.
struct BufferPool {
  Context& ctx;
  explicit BufferPool(Context& c) : ctx(c) {}
  ~BufferPool() { trim(); }
  Buffer take(VkDeviceSize size, VkBufferUsageFlags extra_usage, const char* what, bool windowed);
  void give(Buffer b) {
    std::lock_guard<std::mutex> lock(m);
    free.push_back(b);
  }
  void trim() {  // frees what no frame took
    std::lock_guard<std::mutex> lock(m);
    for (Buffer& b : free) destroy_buffer(ctx, b);
    free.clear();
  }

 private:
  std::mutex m;
  std::vector<Buffer> free;
};

// Owns a set of buffers for one frame; on scope exit frees them, or gives
// them back to `pool`.
struct BufferSet {
  Context& ctx;
  std::shared_ptr<BufferPool> pool;
  std::deque<Buffer> buffers;  // a deque keeps references stable
  explicit BufferSet(Context& c, std::shared_ptr<BufferPool> p = nullptr) : ctx(c), pool(std::move(p)) {}
  ~BufferSet() {
    for (auto& b : buffers)
      if (b.buffer != VK_NULL_HANDLE) pool ? pool->give(b) : destroy_buffer(ctx, b);
  }
  Buffer& add(VkDeviceSize size, VkBufferUsageFlags extra_usage = 0, const char* what = "a buffer",
              bool windowed = false) {
    return buffers.emplace_back(pool ? pool->take(size, extra_usage, what, windowed)
                                     : create_buffer(ctx, size, extra_usage, what, windowed));
  }
  // `b` (one of this set's) is the caller's from now on.
  Buffer release(Buffer& b) {
    Buffer out = b;
    b = Buffer{};
    return out;
  }
};

}  // namespace vks

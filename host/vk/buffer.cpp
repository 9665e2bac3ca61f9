#include "vk/buffer.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <string>

#include "util/parallel.h"
#include "vk/check.h"

namespace vks {
namespace {

uint32_t find_memory(const Context& ctx, uint32_t type_bits, VkMemoryPropertyFlags want) {
  for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
  return UINT32_MAX;
}

Buffer make(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool host, const char* what = "a buffer",
            bool windowed = false) {
  Buffer b;
  b.size = size < 16 ? 16 : size;
  auto mib = [](VkDeviceSize n) { return std::to_string((n + (1 << 20) - 1) >> 20); };
  if (windowed && b.size > ctx.max_allocation)
    throw std::runtime_error(std::string(what) + " needs " + mib(b.size) + " MiB, more than the " +
                             std::to_string(ctx.max_allocation >> 20) + " MiB the device allocates at once");
  if (!windowed && b.size > ctx.props.limits.maxStorageBufferRange && (usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT))
    throw std::runtime_error(std::string(what) + " needs " + mib(b.size) + " MiB, more than the " +
                             std::to_string(ctx.props.limits.maxStorageBufferRange >> 20) +
                             " MiB the device binds as one storage buffer (vkscan splits images into bands of "
                             "rows and triangles into chunks, but not this)");
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = b.size;
  bci.usage = usage;
  VK_CHECK(vkCreateBuffer(ctx.device, &bci, nullptr, &b.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
  constexpr VkMemoryPropertyFlags visible = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  uint32_t type = UINT32_MAX;
  if (host) {
    type = find_memory(ctx, req.memoryTypeBits, visible);
  } else {
    type = find_memory(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | visible);
    if (type == UINT32_MAX) type = find_memory(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  }
  if (type == UINT32_MAX) throw std::runtime_error("no suitable Vulkan memory type");
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = type;
  VkResult r = vkAllocateMemory(ctx.device, &mai, nullptr, &b.memory);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    throw_vk(r, "vkAllocateMemory", __FILE__, __LINE__);
  }
  VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
  if (ctx.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
    VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

}  // namespace

Buffer create_buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags extra_usage, const char* what, bool windowed) {
  Buffer b = make(ctx, size,
                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | extra_usage,
                  false, what, windowed);
  b.extra_usage = extra_usage;
  return b;
}

Buffer BufferPool::take(VkDeviceSize size, VkBufferUsageFlags extra_usage, const char* what, bool windowed) {
  const VkDeviceSize rounded = size < 16 ? 16 : size;
  {
    std::lock_guard<std::mutex> lock(m);
    for (size_t i = 0; i < free.size(); ++i)
      if (free[i].size == rounded && free[i].extra_usage == extra_usage) {
        Buffer b = free[i];
        free[i] = free.back();
        free.pop_back();
        return b;
      }
  }
  return create_buffer(ctx, size, extra_usage, what, windowed);
}

VkBufferView texel_view(Context& ctx, const Buffer& b, VkDeviceSize offset, VkDeviceSize size, uint32_t words) {
  if (size == VK_WHOLE_SIZE) size = b.size - offset;
  size -= size % (4 * words);
  if (size / (4 * words) > ctx.props.limits.maxTexelBufferElements)
    throw std::runtime_error(
        "a buffer read as " + std::to_string(size / (4 * words)) + " texels of " + std::to_string(words) +
        " words exceeds the device's " + std::to_string(ctx.props.limits.maxTexelBufferElements) +
        " texels per texel buffer (maxTexelBufferElements): the scene's textures or shadow maps are too large for it");
  for (const TexelView& v : b.views)
    if (v.offset == offset && v.size == size && v.words == words) return v.view;
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = b.buffer;
  info.format = words == 4 ? VK_FORMAT_R32G32B32A32_UINT : words == 2 ? VK_FORMAT_R32G32_UINT : VK_FORMAT_R32_UINT;
  info.offset = offset;
  info.range = size;
  VkBufferView view;
  VK_CHECK(vkCreateBufferView(ctx.device, &info, nullptr, &view));
  b.views.push_back({offset, size, words, view});
  return view;
}

void destroy_buffer(Context& ctx, Buffer& b) {
  for (const TexelView& v : b.views) vkDestroyBufferView(ctx.device, v.view, nullptr);
  if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
  if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
  b = Buffer{};
}

void upload(Context& ctx, Buffer& b, const void* data, size_t bytes) {
  if (bytes == 0) return;
  if (b.mapped) {
    parallel_copy(b.mapped, data, bytes);
    return;
  }
  Buffer staging = make(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped, data, bytes);
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, staging.buffer, b.buffer, 1, &region);
  });
  destroy_buffer(ctx, staging);
}

void share_with_every_core(const Context& ctx, std::initializer_list<std::pair<const Buffer*, size_t>> parts) {
  WorkerPool& pool = WorkerPool::get();
  if (ctx.props.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU || pool.workers() == 0 || pool.workers() + 1 > kShareThreads)
    return;
  std::atomic<uint64_t> sink = 0;  // what was read, so that the reads stay
  pool.on_every_thread([&] {
    uint64_t sum = 0;
    for (const auto& [b, bytes] : parts) {
      if (!b->mapped) continue;
      const auto* line = static_cast<const volatile uint8_t*>(b->mapped);
      for (size_t at = 0; at < std::min<size_t>(bytes, b->size); at += 64) sum += line[at];
    }
    sink.fetch_add(sum, std::memory_order_relaxed);
  });
}

void download(Context& ctx, const Buffer& b, void* data, size_t bytes) {
  if (bytes == 0) return;
  if (b.mapped) {
    parallel_copy(data, b.mapped, bytes);
    return;
  }
  Buffer staging = make(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, b.buffer, staging.buffer, 1, &region);
  });
  std::memcpy(data, staging.mapped, bytes);
  destroy_buffer(ctx, staging);
}

}  // namespace vks

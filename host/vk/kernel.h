// A compute kernel: a pipeline from embedded SPIR-V whose buffers are bound
// with push descriptors by their binding numbers (the *_BINDING_* names of
// shaders/shared/), and a one-line dispatch that checks the push-constant
// size and that every binding the kernel declares is bound exactly once.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

#include "vk/buffer.h"
#include "vk/context.h"
#include "kernels/kernels.h"

namespace vks {

struct Kernel {
  std::string name;
  uint32_t bindings = 0;
  uint64_t texel_bindings = 0;  // KernelSpec::texel_bindings
  uint32_t push_size = 0;
  uint32_t group_size = 0;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

// `constants` are the kernel's uint specialization constants, constant_id 0, 1, ...:
// the driver folds them, so code they switch off costs nothing (lavapipe runs
// both sides of a branch otherwise).
Kernel create_kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv, uint32_t bindings,
                     uint64_t texel_bindings, uint32_t push_size, uint32_t group_size,
                     std::span<const uint32_t> constants = {});
void destroy_kernel(Context& ctx, Kernel& k);

// A kernel of kernels.h to create: spirv::compute(spec.file) specialized
// with `constants` ahead of the driver (kernels/variants.h).
struct KernelRequest {
  const KernelSpec* spec;
  std::vector<uint32_t> constants;
  Kernel* out;
};
// Creates them all, on the worker threads (the driver compiles each
// pipeline, and lavapipe compiles one on one core), and adds to ctx's
// pipeline counts and time (the batch's wall time).
void create_kernels(Context& ctx, std::span<const KernelRequest> requests);

// A binding: a whole buffer, or the window [offset, offset + size) of one
// larger than a binding may be (a chunk's triangles).
struct BufferRange {
  const Buffer* buffer;
  VkDeviceSize offset = 0, size = VK_WHOLE_SIZE;
  BufferRange(const Buffer* b) : buffer(b) {}
  BufferRange(const Buffer* b, VkDeviceSize o, VkDeviceSize s) : buffer(b), offset(o), size(s) {}
};

// A buffer bound to a kernel's binding, by the binding's name:
// {SHADE_BINDING_ZBUF, zbuf}.
struct Bound {
  uint32_t binding;
  BufferRange range;
};
// A list of them, written in place ({{...}, {...}}) or built (std::vector<Bound>).
using Bindings = std::span<const Bound>;
using BindingList = std::initializer_list<Bound>;

// uint specialization constants 0, 1, ... as a pipeline takes them (get() is
// null for none; it points into this object, which is not copied).
struct Specialization {
  std::vector<VkSpecializationMapEntry> entries;
  VkSpecializationInfo info{};
  explicit Specialization(std::span<const uint32_t> constants);
  Specialization(const Specialization&) = delete;
  const VkSpecializationInfo* get() const { return entries.empty() ? nullptr : &info; }
};

// `buffers` in binding order: each of the bindings 0 .. count - 1 exactly
// once, else std::logic_error naming `what` and the binding.
std::vector<const BufferRange*> by_binding(Bindings buffers, uint32_t count, const std::string& what);

// Pushes `buffers` to their bindings, which must be 0 .. count - 1, each once
// (std::logic_error otherwise, naming `what`): storage buffers, or texel
// buffer views where `texel_bindings` says so (TEXEL_BINDING).
void push_buffers(Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint point, VkPipelineLayout layout,
                  uint64_t texel_bindings, Bindings buffers, uint32_t count, const std::string& what);
inline void push_buffers(Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint point, VkPipelineLayout layout,
                         uint64_t texel_bindings, BindingList buffers, uint32_t count, const std::string& what) {
  push_buffers(ctx, cmd, point, layout, texel_bindings, Bindings(buffers.begin(), buffers.size()), count, what);
}

// Records one dispatch of `invocations` threads (spread over a 2D grid of groups
// when it exceeds the 65,535-group limit; kernels index with LINEAR_INVOCATION).
void dispatch_raw(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const void* push,
                  uint32_t push_size, uint64_t invocations);

template <class Push>
void dispatch(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const Push& push,
              uint64_t invocations) {
  dispatch_raw(ctx, cmd, k, buffers, &push, sizeof(Push), invocations);
}
template <class Push>
void dispatch(Context& ctx, VkCommandBuffer cmd, const Kernel& k, BindingList buffers, const Push& push,
              uint64_t invocations) {
  dispatch_raw(ctx, cmd, k, Bindings(buffers.begin(), buffers.size()), &push, sizeof(Push), invocations);
}

// Records a dispatch whose group counts (x, y, z) the device wrote to the
// first 12 bytes of `args` (the shading pass over classify.comp's run list).
void dispatch_indirect_raw(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const void* push,
                           uint32_t push_size, const Buffer& args);

template <class Push>
void dispatch_indirect(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const Push& push,
                       const Buffer& args) {
  dispatch_indirect_raw(ctx, cmd, k, buffers, &push, sizeof(Push), args);
}

}  // namespace vks

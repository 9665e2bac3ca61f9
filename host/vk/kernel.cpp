#include "vk/kernel.h"

#include <chrono>

#include <stdexcept>
#include <vector>

#include "vk/check.h"
#include "vk/spirv.h"
#include "kernels/variants.h"
#include "util/clock.h"
#include "util/parallel.h"

namespace vks {

Kernel create_kernel(Context& ctx, std::string name, std::span<const uint32_t> spirv, uint32_t bindings,
                     uint64_t texel_bindings, uint32_t push_size, uint32_t group_size,
                     std::span<const uint32_t> constants) {
  Kernel k;
  k.name = std::move(name);
  k.bindings = bindings;
  k.texel_bindings = texel_bindings;
  k.push_size = push_size;
  k.group_size = group_size;

  std::vector<VkDescriptorSetLayoutBinding> slots(bindings);
  for (uint32_t i = 0; i < bindings; ++i)
    slots[i] = {i, descriptor_type(texel_bindings, i), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dli.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  dli.bindingCount = bindings;
  dli.pBindings = slots.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &dli, nullptr, &k.set_layout));

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &k.set_layout;
  pli.pushConstantRangeCount = push_size ? 1 : 0;
  pli.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(ctx.device, &pli, nullptr, &k.layout));

  VkShaderModuleCreateInfo smi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smi.codeSize = spirv.size_bytes();
  smi.pCode = spirv.data();
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(ctx.device, &smi, nullptr, &module));
  VkComputePipelineCreateInfo cpi{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpi.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  cpi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  cpi.stage.module = module;
  cpi.stage.pName = "main";
  const Specialization spec(constants);
  cpi.stage.pSpecializationInfo = spec.get();
  cpi.layout = k.layout;
  VkResult r = vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &cpi, nullptr, &k.pipeline);
  vkDestroyShaderModule(ctx.device, module, nullptr);
  VK_CHECK(r);
  return k;
}

void create_kernels(Context& ctx, std::span<const KernelRequest> requests) {
  const auto t0 = Clock::now();
  std::vector<uint8_t> from_cache(requests.size(), 0);
  WorkerPool::get().run(requests.size(), [&](size_t i) {
    const KernelSpec& spec = *requests[i].spec;
    std::string name = spec.file;
    name = name.substr(0, name.find('.'));
    Variant v = kernel_variant(name, spirv::compute(spec.file), requests[i].constants);
    from_cache[i] = v.from_cache;
    *requests[i].out =
        create_kernel(ctx, name, v.words, spec.bindings, spec.texel_bindings, spec.push_size, spec.group_size);
  });
  ctx.pipeline_ms += ms_since(t0);
  ctx.pipelines_created += uint32_t(requests.size());
  for (uint8_t c : from_cache) ctx.variants_from_cache += c;
}

void destroy_kernel(Context& ctx, Kernel& k) {
  if (k.pipeline) vkDestroyPipeline(ctx.device, k.pipeline, nullptr);
  if (k.layout) vkDestroyPipelineLayout(ctx.device, k.layout, nullptr);
  if (k.set_layout) vkDestroyDescriptorSetLayout(ctx.device, k.set_layout, nullptr);
  k = Kernel{};
}

Specialization::Specialization(std::span<const uint32_t> constants) {
  for (uint32_t i = 0; i < constants.size(); ++i) entries.push_back({i, i * 4u, 4});
  info = {uint32_t(entries.size()), entries.data(), constants.size_bytes(), constants.data()};
}

std::vector<const BufferRange*> by_binding(Bindings buffers, uint32_t count, const std::string& what) {
  if (buffers.size() != count)
    throw std::logic_error(what + ": " + std::to_string(buffers.size()) + " buffers bound, the kernel declares " +
                           std::to_string(count));
  std::vector<const BufferRange*> at(count, nullptr);
  for (const Bound& b : buffers) {
    if (b.binding >= count || at[b.binding])
      throw std::logic_error(what + ": binding " + std::to_string(b.binding) +
                             (b.binding >= count ? " is not declared" : " is bound twice"));
    at[b.binding] = &b.range;
  }
  return at;
}

void push_buffers(Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint point, VkPipelineLayout layout,
                  uint64_t texel_bindings, Bindings buffers, uint32_t count, const std::string& what) {
  const std::vector<const BufferRange*> at = by_binding(buffers, count, what);
  std::vector<VkDescriptorBufferInfo> infos(count);
  std::vector<VkBufferView> views(count, VK_NULL_HANDLE);
  std::vector<VkWriteDescriptorSet> writes(count, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET});
  for (uint32_t i = 0; i < count; ++i) {
    const BufferRange& b = *at[i];
    infos[i] = {b.buffer->buffer, b.offset, b.size};
    const uint32_t words = texel_words(texel_bindings, i);
    if (words) views[i] = texel_view(ctx, *b.buffer, b.offset, b.size, words);
    VkWriteDescriptorSet& w = writes[i];
    w.dstBinding = i;
    w.descriptorCount = 1;
    w.descriptorType = descriptor_type(texel_bindings, i);
    if (views[i])
      w.pTexelBufferView = &views[i];
    else
      w.pBufferInfo = &infos[i];
  }
  ctx.push_descriptors(cmd, point, layout, 0, count, writes.data());
}

namespace {

// Binds the kernel, its buffers (checked against its declared interface) and push constants.
void bind(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const void* push, uint32_t push_size) {
  if (push_size != k.push_size)
    throw std::logic_error(k.name + ": push constants of " + std::to_string(push_size) +
                           " bytes, the kernel declares " + std::to_string(k.push_size));
  by_binding(buffers, k.bindings, k.name);  // checked before anything is recorded
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline);
  push_buffers(ctx, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout, k.texel_bindings, buffers, k.bindings, k.name);
  if (push_size) vkCmdPushConstants(cmd, k.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size, push);
}

}  // namespace

void dispatch_raw(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const void* push,
                  uint32_t push_size, uint64_t invocations) {
  bind(ctx, cmd, k, buffers, push, push_size);
  if (invocations == 0) return;
  uint64_t groups = (invocations + k.group_size - 1) / k.group_size;
  uint64_t max_x = ctx.props.limits.maxComputeWorkGroupCount[0];
  uint64_t gx = groups < max_x ? groups : max_x;
  uint64_t gy = (groups + gx - 1) / gx;
  if (gy > ctx.props.limits.maxComputeWorkGroupCount[1])
    throw std::runtime_error(k.name + ": " + std::to_string(invocations) +
                             " invocations exceed the device's dispatch limits");
  vkCmdDispatch(cmd, uint32_t(gx), uint32_t(gy), 1);
}

void dispatch_indirect_raw(Context& ctx, VkCommandBuffer cmd, const Kernel& k, Bindings buffers, const void* push,
                           uint32_t push_size, const Buffer& args) {
  bind(ctx, cmd, k, buffers, push, push_size);
  vkCmdDispatchIndirect(cmd, args.buffer, 0);
}

}  // namespace vks

// Vulkan's own graphics pipeline as vkscan uses it: the peer rasterizer of the
// tests and the benchmark baseline. Offscreen color + depth targets, a pipeline
// from a description, and one recorded pass (clear, draw, copy out).
#pragma once
#include <functional>
#include <span>
#include <vector>
#include <vulkan/vulkan.h>

#include <glm/glm.hpp>

#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/image.h"

namespace vks {

struct RenderTarget {
  int width = 0, height = 0;
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  Image color, depth;  // depth: D32_SFLOAT, cleared to 0 (reversed depth), GREATER wins
};

RenderTarget create_target(Context& ctx, int width, int height, VkFormat color_format);
void destroy_target(Context& ctx, RenderTarget& t);

struct GraphicsPipelineDesc {
  std::span<const uint32_t> vert, frag;  // no fragment stage: a depth-only pass (no color attachment)
  uint32_t vertex_stride = 0;
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  bool cull_back = true;                 // counter-clockwise front faces, as vkscan's
  bool dynamic_viewport = false;         // set by the pass (vkCmdSetViewport, vkCmdSetScissor), not the target
  uint32_t storage_buffers = 0;          // bindings 0.. for the fragment stage (push descriptors)
  uint64_t texel_bindings = 0;           // those of them that are texel buffers (TEXEL_BINDING, kernels.h)
  uint64_t image_bindings = 0;           // those that are combined image samplers (bit i: binding i)
  uint32_t push_size = 0;                // push constants for both stages
  std::vector<uint32_t> frag_constants;  // the fragment stage's uint specialization constants 0, 1, ...
};

struct GraphicsPipeline {
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

GraphicsPipeline create_graphics_pipeline(Context& ctx, const RenderTarget& target, const GraphicsPipelineDesc& d);
void destroy_graphics_pipeline(Context& ctx, GraphicsPipeline& p);

// Clears the target (color `clear`, depth 0), records `draw` inside dynamic
// rendering, and copies the color (and the depth, if `depth_out`; else the
// depth is not stored: DONT_CARE) into buffers.
void record_pass(VkCommandBuffer cmd, const RenderTarget& t, VkClearColorValue clear,
                 const std::function<void(VkCommandBuffer)>& draw, const Buffer* color_out, const Buffer* depth_out);

// A benchmark baseline's frame: one pass over `t` cleared to `background`,
// submitted and waited for, its color copied into `color_out` where given.
void draw_and_wait(Context& ctx, const RenderTarget& t, glm::vec3 background,
                   const std::function<void(VkCommandBuffer)>& draw, const Buffer* color_out);

// The RGBA8 pixels of `t` that a pass copied into `color_out`.
std::vector<uint32_t> read_rgba8(Context& ctx, const RenderTarget& t, const Buffer& color_out);

}  // namespace vks

// The peer rasterizer: Vulkan's own graphics pipeline (vertex + fragment shader
// writing gl_PrimitiveID, hardware depth test) drawing the same clip-space
// triangles, used by the tests as an independent check of coverage.
#include <stdexcept>

#include "vk/buffer.h"
#include "vk/gpu.h"
#include "vk/raster_pipeline.h"
#include "vk/spirv.h"

namespace vks {

PeerImages render_peer(Gpu& gpu, const std::vector<glm::vec4>& clip, int width, int height, bool cull_back) {
  Context& ctx = gpu.context();
  if (!ctx.has_peer_features)
    throw std::runtime_error(gpu.device_name() +
                             ": the peer needs Vulkan 1.3 dynamic rendering "
                             "and the geometryShader feature (gl_PrimitiveID)");
  const size_t pixels = size_t(width) * size_t(height);
  BufferSet buffers(ctx);
  Buffer& vertices = buffers.add(clip.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  Buffer& ids_out = buffers.add(pixels * 4);
  Buffer& depth_out = buffers.add(pixels * 4);
  upload(ctx, vertices, clip);
  RenderTarget target = create_target(ctx, width, height, VK_FORMAT_R32_UINT);
  GraphicsPipelineDesc d;
  d.vert = spirv::peer_vert(), d.frag = spirv::peer_frag();
  d.vertex_stride = sizeof(glm::vec4);
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}};
  d.cull_back = cull_back;
  GraphicsPipeline pipe = create_graphics_pipeline(ctx, target, d);
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    record_pass(
        cmd, target, VkClearColorValue{},
        [&](VkCommandBuffer c) {
          vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe.pipeline);
          VkDeviceSize offset = 0;
          vkCmdBindVertexBuffers(c, 0, 1, &vertices.buffer, &offset);
          vkCmdDraw(c, uint32_t(clip.size()), 1, 0, 0);
        },
        &ids_out, &depth_out);
  });
  PeerImages out;
  out.ids.resize(pixels);
  out.depth.resize(pixels);
  download(ctx, ids_out, out.ids.data(), pixels * 4);
  download(ctx, depth_out, out.depth.data(), pixels * 4);
  destroy_graphics_pipeline(ctx, pipe);
  destroy_target(ctx, target);
  return out;
}

}  // namespace vks

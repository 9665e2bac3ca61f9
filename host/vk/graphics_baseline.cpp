#include <stdexcept>

#include "shaders/shared/baseline.h"
#include "vk/buffer.h"
#include "vk/gpu.h"
#include "vk/kernel.h"
#include "vk/raster_pipeline.h"
#include "vk/spirv.h"

namespace vks {

struct GraphicsBaseline::State {
  Context& ctx;
  const Frame& f;
  BufferSet buffers;
  Buffer *vertices, *indices, *materials, *lights, *tri_material, *image;
  uint32_t index_count = 0;
  RenderTarget target;
  GraphicsPipeline pipe;
  State(Context& c, const Frame& frame) : ctx(c), f(frame), buffers(c) {}
};

GraphicsBaseline::GraphicsBaseline(Gpu& gpu, const Frame& f) {
  Context& ctx = gpu.context();
  if (!ctx.has_peer_features)
    throw std::runtime_error(gpu.device_name() +
                             ": the graphics baseline needs Vulkan 1.3 dynamic rendering "
                             "and the geometryShader feature (gl_PrimitiveID)");
  s_ = std::make_unique<State>(ctx, f);
  std::vector<uint32_t> indices, tri_material;
  for (const TriShade& t : f.shade) {
    indices.insert(indices.end(), {t.v0, t.v1, t.v2});
    tri_material.push_back(t.material);
  }
  s_->index_count = uint32_t(indices.size());
  BufferSet& b = s_->buffers;
  s_->vertices = &b.add(f.vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  s_->indices = &b.add(indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  s_->materials = &b.add(f.materials.size() * sizeof(Material));
  s_->lights = &b.add(f.lights.size() * sizeof(Light));
  s_->tri_material = &b.add(tri_material.size() * sizeof(uint32_t));
  s_->image = &b.add(size_t(f.width) * f.height * 4);
  upload(ctx, *s_->vertices, f.vertices);
  upload(ctx, *s_->indices, indices);
  upload(ctx, *s_->materials, f.materials);
  const GroupedLights lights = group_lights(f.lights, f.highlights);
  upload(ctx, *s_->lights, lights.lights);
  upload(ctx, *s_->tri_material, tri_material);
  s_->target = create_target(ctx, f.width, f.height, VK_FORMAT_R8G8B8A8_SRGB);
  GraphicsPipelineDesc d;
  d.vert = spirv::baseline_vert(), d.frag = spirv::baseline_frag();
  d.vertex_stride = sizeof(Vertex);
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  d.cull_back = true;
  d.storage_buffers = BASELINE_BINDING_COUNT;
  d.texel_bindings = BASELINE_TEXEL_BINDINGS;
  d.push_size = sizeof(BaselinePush);
  d.frag_constants = light_group_constants(lights.groups);  // as the compute path's
  s_->pipe = create_graphics_pipeline(ctx, s_->target, d);
}

GraphicsBaseline::~GraphicsBaseline() {
  destroy_graphics_pipeline(s_->ctx, s_->pipe);
  destroy_target(s_->ctx, s_->target);
}

void GraphicsBaseline::run() { draw(false); }

void GraphicsBaseline::draw(bool copy_out) {
  State& s = *s_;
  const Frame& f = s.f;
  const BaselinePush push{f.clip_from_world, f.eye.x, f.eye.y, f.eye.z, f.eye.w, f.exposure, f.tonemap, 0, 0};
  draw_and_wait(
      s.ctx, s.target, f.background,
      [&](VkCommandBuffer c) {
        vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.pipe.pipeline);
        push_buffers(s.ctx, c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.pipe.layout, BASELINE_TEXEL_BINDINGS,
                     {{BASELINE_BINDING_MATERIALS, s.materials},
                      {BASELINE_BINDING_LIGHTS, s.lights},
                      {BASELINE_BINDING_TRI_MATERIAL, s.tri_material}},
                     BASELINE_BINDING_COUNT, "the graphics baseline");
        vkCmdPushConstants(c, s.pipe.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                           &push);
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(c, 0, 1, &s.vertices->buffer, &offset);
        vkCmdBindIndexBuffer(c, s.indices->buffer, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(c, s.index_count, 1, 0, 0, 0);
      },
      copy_out ? s.image : nullptr);
}

std::vector<uint32_t> GraphicsBaseline::image() {
  draw(true);
  return read_rgba8(s_->ctx, s_->target, *s_->image);
}

}  // namespace vks

// The point cloud's benchmark baseline (gpu.h: PointsBaseline): lavapipe's
// (or the GPU's) own POINT_LIST drawing, the peer of raster_points.comp.
#include <stdexcept>

#include "shaders/shared/baseline.h"
#include "vk/buffer.h"
#include "vk/gpu.h"
#include "vk/raster_pipeline.h"
#include "vk/spirv.h"

namespace vks {

struct PointsBaseline::State {
  Context& ctx;
  const Frame& f;
  BufferSet buffers;
  Buffer *vertices, *image;
  uint32_t count = 0;
  RenderTarget target;
  GraphicsPipeline pipe;
  State(Context& c, const Frame& frame) : ctx(c), f(frame), buffers(c) {}
};

namespace {

// A point as the vertex stage reads it: WC position, then linear color.
struct PointVertex {
  glm::vec3 position, color;
};

}  // namespace

PointsBaseline::PointsBaseline(Gpu& gpu, const Frame& f, const std::vector<Mesh>& meshes) {
  Context& ctx = gpu.context();
  if (!ctx.has_peer_features)
    throw std::runtime_error(gpu.device_name() + ": the graphics baseline needs Vulkan 1.3 dynamic rendering");
  s_ = std::make_unique<State>(ctx, f);
  std::vector<PointVertex> points;
  for (const Mesh& m : meshes)
    for (uint32_t v : m.points) {
      const PointColor& c = f.point_colors[points.size()];  // in id order, as the meshes list them
      points.push_back({glm::vec3(m.model * glm::vec4(m.positions[v], 1.0f)), {c.r, c.g, c.b}});
    }
  if (points.size() != f.point_colors.size()) throw std::logic_error("PointsBaseline: the frame is not the meshes'");
  s_->count = uint32_t(points.size());
  s_->vertices = &s_->buffers.add(points.size() * sizeof(PointVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  s_->image = &s_->buffers.add(size_t(f.width) * f.height * 4);
  upload(ctx, *s_->vertices, points);
  s_->target = create_target(ctx, f.width, f.height, VK_FORMAT_R8G8B8A8_SRGB);
  GraphicsPipelineDesc d;
  d.vert = spirv::points_baseline_vert(), d.frag = spirv::points_baseline_frag();
  d.vertex_stride = sizeof(PointVertex);
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  d.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  d.cull_back = false;
  d.push_size = sizeof(PointsBaselinePush);
  s_->pipe = create_graphics_pipeline(ctx, s_->target, d);
}

PointsBaseline::~PointsBaseline() {
  destroy_graphics_pipeline(s_->ctx, s_->pipe);
  destroy_target(s_->ctx, s_->target);
}

void PointsBaseline::run() { draw(false); }

void PointsBaseline::draw(bool copy_out) {
  State& s = *s_;
  const Frame& f = s.f;
  const PointsBaselinePush push{f.clip_from_world, float(f.point_size), f.exposure, f.tonemap, 0};
  draw_and_wait(
      s.ctx, s.target, f.background,
      [&](VkCommandBuffer c) {
        vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.pipe.pipeline);
        vkCmdPushConstants(c, s.pipe.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                           &push);
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(c, 0, 1, &s.vertices->buffer, &offset);
        vkCmdDraw(c, s.count, 1, 0, 0);
      },
      copy_out ? s.image : nullptr);
}

std::vector<uint32_t> PointsBaseline::image() {
  draw(true);
  return read_rgba8(s_->ctx, s_->target, *s_->image);
}

}  // namespace vks

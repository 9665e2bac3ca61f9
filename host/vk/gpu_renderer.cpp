#include <stdexcept>

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/gpu.h"
#include "vk/kernel.h"
#include "vk/spirv.h"
#include "../shaders/shared/hemicube.h"

namespace vks {

Gpu::Gpu(const GpuOptions& options) : ctx_(std::make_unique<Context>()) {
  try {
    create_context(*ctx_, {options.device, options.validation});
  } catch (...) {
    destroy_context(*ctx_);
    throw;
  }
}
Gpu::~Gpu() { destroy_context(*ctx_); }
std::string Gpu::device_name() const { return ctx_->props.deviceName; }
uint32_t Gpu::max_image_dimension() const { return ctx_->props.limits.maxImageDimension2D; }
uint64_t Gpu::validation_messages() const { return ctx_->validation_messages; }

struct GpuRenderer::Kernels {
  Kernel raster, lines, corners, shade, resolve, hemicube;
};

GpuRenderer::GpuRenderer(Gpu& gpu) : gpu_(gpu), k_(std::make_unique<Kernels>()) {
  Context& ctx = gpu.context();
  k_->raster = create_kernel(ctx, "raster", spirv::raster(), RASTER_BINDING_COUNT,
                             sizeof(RasterPush), RASTER_GROUP_SIZE);
  k_->lines = create_kernel(ctx, "raster_lines", spirv::raster_lines(), LINES_BINDING_COUNT,
                            sizeof(LinePush), LINES_GROUP_SIZE);
  k_->hemicube = create_kernel(ctx, "hemicube_sum", spirv::hemicube_sum(), HEMICUBE_BINDING_COUNT,
                               sizeof(HemicubePush), HEMICUBE_GROUP_SIZE);
  k_->corners = create_kernel(ctx, "light_corners", spirv::light_corners(), CORNERS_BINDING_COUNT,
                              sizeof(CornersPush), SHADE_GROUP_SIZE);
  k_->shade = create_kernel(ctx, "shade", spirv::shade(), SHADE_BINDING_COUNT, sizeof(ShadePush),
                            SHADE_GROUP_SIZE);
  k_->resolve = create_kernel(ctx, "resolve", spirv::resolve(), RESOLVE_BINDING_COUNT,
                              sizeof(ResolvePush), SHADE_GROUP_SIZE);
}

GpuRenderer::~GpuRenderer() {
  Context& ctx = gpu_.context();
  destroy_kernel(ctx, k_->raster);
  destroy_kernel(ctx, k_->lines);
  destroy_kernel(ctx, k_->hemicube);
  destroy_kernel(ctx, k_->corners);
  destroy_kernel(ctx, k_->shade);
  destroy_kernel(ctx, k_->resolve);
}

FrameImages GpuRenderer::render(const Frame& f, bool aovs) {
  Context& ctx = gpu_.context();
  const uint64_t pixels = uint64_t(f.width) * uint64_t(f.height);
  BufferSet buffers(ctx);
  Buffer& tris = buffers.add(f.tris.size() * sizeof(RasterTri));
  Buffer& jobs = buffers.add(f.jobs.size() * sizeof(RasterJob));
  Buffer& shade = buffers.add(f.shade.size() * sizeof(TriShade));
  Buffer& vertices = buffers.add(f.vertices.size() * sizeof(Vertex));
  Buffer& materials = buffers.add(f.materials.size() * sizeof(Material));
  Buffer& lights = buffers.add(f.lights.size() * sizeof(Light));
  const bool any_corners = f.needs_corners || !f.given_corners.empty();
  Buffer& corners = buffers.add(any_corners ? f.shade.size() * sizeof(Corners) : 0);
  Buffer& zbuf = buffers.add(pixels * sizeof(uint64_t));
  Buffer& color = buffers.add(pixels * sizeof(glm::vec4));
  Buffer& aov = buffers.add(aovs ? pixels * sizeof(AovTexel) : 0);
  Buffer& image = buffers.add(pixels * sizeof(uint32_t));
  Buffer& counters = buffers.add(sizeof(uint32_t));
  const bool wire = f.wireframe != Wireframe::off;
  Buffer& segs = buffers.add(f.segs.size() * sizeof(LineSeg));
  Buffer& line_jobs = buffers.add(f.line_jobs.size() * sizeof(LineJob));
  Buffer& edges = buffers.add(f.edges.size() * sizeof(EdgeFaces));
  Buffer& tri_faces = buffers.add(wire ? f.tri_faces.size() * sizeof(uint) : 0);
  Buffer& lbuf = buffers.add(wire ? pixels * sizeof(uint32_t) : 0);
  upload(ctx, segs, f.segs);
  upload(ctx, line_jobs, f.line_jobs);
  upload(ctx, edges, f.edges);
  if (wire) upload(ctx, tri_faces, f.tri_faces);
  upload(ctx, tris, f.tris);
  upload(ctx, jobs, f.jobs);
  upload(ctx, shade, f.shade);
  upload(ctx, vertices, f.vertices);
  upload(ctx, materials, f.materials);
  upload(ctx, lights, f.lights);
  upload(ctx, corners, f.given_corners);  // light_corners.comp fills in the lit ones

  constexpr uint32_t kStamps = 7;
  VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
  qpi.queryCount = kStamps;
  VkQueryPool queries;
  VK_CHECK(vkCreateQueryPool(ctx.device, &qpi, nullptr, &queries));

  const uint light_count = uint(f.lights.size());
  const RasterPush rp{uint(f.width), uint(f.height), uint(f.jobs.size()), 0};
  const CornersPush cp{uint(f.shade.size()), light_count, f.eye.x, f.eye.y, f.eye.z, f.eye.w, 0, 0};
  const bool show_solid = f.wireframe == Wireframe::off || f.wireframe == Wireframe::overlay;
  const ShadePush sp{uint(f.width), uint(f.height), light_count, aovs ? 1u : 0u,
                     f.eye.x, f.eye.y, f.eye.z, f.eye.w,
                     f.background.r, f.background.g, f.background.b, show_solid ? 1u : 0u,
                     f.line_color.r, f.line_color.g, f.line_color.b, wire ? 1u : 0u};
  const LinePush lp{uint(f.width), uint(f.height), uint(f.line_jobs.size()),
                    f.wireframe == Wireframe::lines ? 0u : 1u, f.line_width, 0, 0, 0};
  const ResolvePush vp{uint(f.width), uint(f.height), f.exposure, f.tonemap};
  try {
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
      vkCmdResetQueryPool(cmd, queries, 0, kStamps);
      auto stamp = [&](uint32_t i) {
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, i);
      };
      stamp(0);
      vkCmdFillBuffer(cmd, zbuf.buffer, 0, VK_WHOLE_SIZE, 0);  // the seed's z = 0: the back plane
      vkCmdFillBuffer(cmd, counters.buffer, 0, VK_WHOLE_SIZE, 0);
      vkCmdFillBuffer(cmd, lbuf.buffer, 0, VK_WHOLE_SIZE, 0);
      barrier(cmd);
      stamp(1);
      dispatch(ctx, cmd, k_->raster, {&tris, &jobs, &zbuf}, rp, f.jobs.size());
      barrier(cmd);
      stamp(2);
      if (wire)
        dispatch(ctx, cmd, k_->lines, {&segs, &line_jobs, &zbuf, &tri_faces, &edges, &lbuf}, lp,
                 f.line_jobs.size());
      stamp(3);
      if (f.needs_corners)
        dispatch(ctx, cmd, k_->corners, {&shade, &vertices, &materials, &lights, &corners}, cp,
                 f.shade.size());
      barrier(cmd);
      stamp(4);
      dispatch(ctx, cmd, k_->shade,
               {&zbuf, &shade, &vertices, &materials, &lights, &corners, &color, &aov, &counters, &lbuf},
               sp, pixels);
      barrier(cmd);
      stamp(5);
      dispatch(ctx, cmd, k_->resolve, {&color, &image}, vp, pixels);
      barrier(cmd);
      stamp(6);
    });
  } catch (...) {
    vkDestroyQueryPool(ctx.device, queries, nullptr);
    throw;
  }
  uint64_t ticks[kStamps];
  VkResult r = vkGetQueryPoolResults(ctx.device, queries, 0, kStamps, sizeof(ticks), ticks,
                                     sizeof(uint64_t),
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
  vkDestroyQueryPool(ctx.device, queries, nullptr);
  VK_CHECK(r);

  FrameImages out;
  out.width = f.width, out.height = f.height;
  out.zbuf.resize(pixels);
  out.color.resize(pixels);
  out.rgba8.resize(pixels);
  uint32_t covered = 0;
  download(ctx, zbuf, out.zbuf.data(), pixels * sizeof(uint64_t));
  download(ctx, color, out.color.data(), pixels * sizeof(glm::vec4));
  download(ctx, image, out.rgba8.data(), pixels * sizeof(uint32_t));
  download(ctx, counters, &covered, sizeof(covered));
  if (wire) {
    out.lines.resize(pixels);
    download(ctx, lbuf, out.lines.data(), pixels * sizeof(uint32_t));
  }
  if (aovs) {
    out.aovs.resize(pixels);
    download(ctx, aov, out.aovs.data(), pixels * sizeof(AovTexel));
  }
  out.covered = covered;
  const double ms = ctx.props.limits.timestampPeriod * 1e-6;
  const char* names[] = {"clear", "raster", "lines", "corners", "shade", "resolve"};
  for (uint32_t i = 0; i + 1 < kStamps; ++i)
    out.times.push_back({names[i], double(ticks[i + 1] - ticks[i]) * ms});
  return out;
}

std::vector<uint64_t> GpuRenderer::hemicube(const std::vector<Frame>& faces,
                                             const std::vector<uint32_t>& tri_patch,
                                             const std::vector<uint64_t>& weights, uint32_t patches) {
  Context& ctx = gpu_.context();
  BufferSet buffers(ctx);
  Buffer& patch_of = buffers.add(tri_patch.size() * sizeof(uint32_t));
  Buffer& cells = buffers.add(weights.size() * sizeof(uint64_t));
  Buffer& row = buffers.add(size_t(patches) * sizeof(uint64_t));
  Buffer& zbuf = buffers.add(size_t(faces[0].width) * faces[0].height * sizeof(uint64_t));
  upload(ctx, patch_of, tri_patch);
  upload(ctx, cells, weights);
  std::vector<Buffer*> tris, jobs;
  for (const Frame& f : faces) {
    tris.push_back(&buffers.add(f.tris.size() * sizeof(RasterTri)));
    jobs.push_back(&buffers.add(f.jobs.size() * sizeof(RasterJob)));
    upload(ctx, *tris.back(), f.tris);
    upload(ctx, *jobs.back(), f.jobs);
  }
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, row.buffer, 0, VK_WHOLE_SIZE, 0);
    for (size_t k = 0; k < faces.size(); ++k) {
      const Frame& f = faces[k];
      const uint cells_in_face = uint(f.width) * uint(f.height);
      vkCmdFillBuffer(cmd, zbuf.buffer, 0, VK_WHOLE_SIZE, 0);
      barrier(cmd);
      dispatch(ctx, cmd, k_->raster, {tris[k], jobs[k], &zbuf},
               RasterPush{uint(f.width), uint(f.height), uint(f.jobs.size()), 0}, f.jobs.size());
      barrier(cmd);
      const uint offset = k == 0 ? 0u : uint(faces[0].width) * uint(faces[0].height);
      dispatch(ctx, cmd, k_->hemicube, {&zbuf, &patch_of, &cells, &row},
               HemicubePush{uint(f.width), uint(f.height), offset, 0}, cells_in_face);
      barrier(cmd);
    }
  });
  std::vector<uint64_t> out(patches);
  download(ctx, row, out.data(), out.size() * sizeof(uint64_t));
  return out;
}

}  // namespace vks

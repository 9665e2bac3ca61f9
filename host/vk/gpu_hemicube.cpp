// GpuRenderer::hemicube: the five faces of a hemicube rasterized into item
// buffers and, with weights, their delta form factors summed per patch.
#include <algorithm>
#include <stdexcept>

#include "kernels/kernels.h"
#include "shaders/shared/hemicube.h"
#include "shaders/shared/raster.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/gpu.h"
#include "vk/gpu_prepared.h"
#include "vk/kernel.h"

namespace vks {
namespace {

// The stamps alternate raster, sum, raster, ...: each interval to its stage.
void add_stage_times(Context& ctx, VkQueryPool queries, uint32_t stamps, GpuRenderer::HemicubeGpuTimes& times) {
  uint64_t ticks[GpuRenderer::kHemicubeStamps];
  if (stamps > GpuRenderer::kHemicubeStamps) throw std::logic_error("hemicube: more timestamps than ticks");
  VK_CHECK(vkGetQueryPoolResults(ctx.device, queries, 0, stamps, sizeof(ticks), ticks, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double ms = ctx.props.limits.timestampPeriod * 1e-6;
  for (uint32_t k = 0; k + 1 < stamps; ++k)
    (k % 2 ? times.sum_ms : times.raster_ms) += double(ticks[k + 1] - ticks[k]) * ms;
}

}  // namespace

std::vector<uint64_t> GpuRenderer::hemicube(const std::vector<Frame>& faces, const std::vector<uint32_t>& tri_patch,
                                            const std::vector<uint64_t>& weights, uint32_t patches,
                                            std::vector<std::vector<uint64_t>>* items, HemicubeGpuTimes* times) {
  Context& ctx = gpu_.context();
  const bool sum = !weights.empty();  // none: the item buffers only
  BufferSet buffers(ctx);
  // The sums' inputs and row, where there are sums.
  Buffer* patch_of = sum ? &buffers.add(std::max<size_t>(tri_patch.size(), 1) * sizeof(uint32_t)) : nullptr;
  Buffer* cells = sum ? &buffers.add(weights.size() * sizeof(uint64_t)) : nullptr;
  Buffer* row = sum ? &buffers.add(std::max<size_t>(patches, 1) * sizeof(uint64_t)) : nullptr;
  std::vector<Buffer*> zbufs;  // one per face, so that all five can be read back
  for (const Frame& f : faces) zbufs.push_back(&buffers.add(size_t(f.width) * f.height * sizeof(uint64_t)));
  if (sum) upload(ctx, *patch_of, tri_patch), upload(ctx, *cells, weights);
  std::vector<Buffer*> tris, jobs;
  for (const Frame& f : faces) {
    tris.push_back(&buffers.add(f.tris.size() * sizeof(RasterTri)));
    jobs.push_back(&buffers.add(f.jobs.size() * sizeof(RasterJob)));
    upload(ctx, *tris.back(), f.tris);
    upload(ctx, *jobs.back(), f.jobs);
  }
  const std::vector<const Kernel*> raster_and_sum =
      sum ? kernels({{kRaster, {}}, {kHemicubeSum, {}}}) : kernels({{kRaster, {}}});
  // With times: a timestamp before each face's raster, between it and its
  // sum, and after the last (a face's raster and sum run back to back, while
  // its z-buffer is in cache).
  const uint32_t stamps = uint32_t(2 * faces.size() + 1);
  if (times && !k_->hemicube_queries) {
    VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qpi.queryCount = kHemicubeStamps;
    VK_CHECK(vkCreateQueryPool(ctx.device, &qpi, nullptr, &k_->hemicube_queries));
  }
  if (stamps > kHemicubeStamps) throw std::logic_error("hemicube: more faces than timestamps");
  auto stamp = [&](VkCommandBuffer cmd, uint32_t i) {
    if (times) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, k_->hemicube_queries, i);
  };
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    if (times) vkCmdResetQueryPool(cmd, k_->hemicube_queries, 0, stamps);
    if (sum) vkCmdFillBuffer(cmd, row->buffer, 0, VK_WHOLE_SIZE, 0);
    for (Buffer* zbuf : zbufs) vkCmdFillBuffer(cmd, zbuf->buffer, 0, VK_WHOLE_SIZE, 0);
    barrier(cmd);
    for (size_t k = 0; k < faces.size(); ++k) {
      const Frame& f = faces[k];
      stamp(cmd, uint32_t(2 * k));
      dispatch(ctx, cmd, *raster_and_sum[0],
               {{RASTER_BINDING_TRIS, tris[k]}, {RASTER_BINDING_JOBS, jobs[k]}, {RASTER_BINDING_ZBUF, zbufs[k]}},
               RasterPush{uint(f.width), uint(f.height), uint(f.jobs.size()), 0}, f.jobs.size());
      barrier(cmd);
      stamp(cmd, uint32_t(2 * k + 1));
      if (!sum) continue;
      const uint offset = k == 0 ? 0u : uint(faces[0].width) * uint(faces[0].height);
      dispatch(ctx, cmd, *raster_and_sum[1],
               {{HEMICUBE_BINDING_ZBUF, zbufs[k]},
                {HEMICUBE_BINDING_TRI_PATCH, patch_of},
                {HEMICUBE_BINDING_WEIGHTS, cells},
                {HEMICUBE_BINDING_ROW, row}},
               HemicubePush{uint(f.width), uint(f.height), offset, 0}, uint(f.width) * uint(f.height));
      barrier(cmd);
    }
    stamp(cmd, stamps - 1);
  });
  if (times) add_stage_times(ctx, k_->hemicube_queries, stamps, *times);
  std::vector<uint64_t> out(sum ? patches : 0);
  if (sum) download(ctx, *row, out.data(), out.size() * sizeof(uint64_t));
  if (items) {
    items->resize(faces.size());
    for (size_t k = 0; k < faces.size(); ++k) {
      (*items)[k].resize(size_t(faces[k].width) * faces[k].height);
      download(ctx, *zbufs[k], (*items)[k].data(), (*items)[k].size() * sizeof(uint64_t));
    }
  }
  return out;
}

}  // namespace vks

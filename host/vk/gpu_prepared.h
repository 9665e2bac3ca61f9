// GpuRenderer's insides, shared by gpu_renderer.cpp (preparing, running and
// reading back a frame) and gpu_frame.cpp (recording a frame's commands).
#pragma once
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "frame/plan.h"
#include "vk/buffer.h"
#include "vk/gpu.h"
#include "vk/kernel.h"

namespace vks {

struct GpuRenderer::Kernels {
  std::map<KernelKey, Kernel> made;               // when a frame first needs them
  VkQueryPool hemicube_queries = VK_NULL_HANDLE;  // made on the first timed hemicube
};

// Buffers a renderer keeps from frame to frame, each back to its pool when
// replaced: the last shadow maps kept (GpuRenderer::keep_shadow_maps), and
// the texture texels of the last frame with textures, uploaded once for
// every frame of the same texels (a scene's TextureSet only ever grows).
struct KeptBuffers {
  std::shared_ptr<Buffer> shadow_texels, texels;
  std::shared_ptr<const std::vector<uint32_t>> texels_source;
  size_t texels_size = 0;
};

// A frame's device buffers and timestamp queries: uploaded once, run any number of times.
struct GpuRenderer::Prepared {
  Context& ctx;
  const Frame& f;
  bool aovs, write_color, wire, any_corners;
  bool keep_zbuf = true;  // the z-buffer is written and read back (always on the raster path)
  uint outputs;           // SHADE_WRITE_* and SHADE_SHOW_* bits
  // This frame's kernels (null: the frame does not dispatch it).
  const Kernel *raster_kernel = nullptr, *lines_kernel = nullptr, *corners_kernel = nullptr, *classify_kernel = nullptr,
               *shadow_tiles_kernel = nullptr, *shade_kernel = nullptr, *points_kernel = nullptr;
  // The tile path's kernel per group of tiles (tiles.h: tile_group), those the frame has.
  std::array<const Kernel*, TILE_GROUPS> tile_kernels{};
  uint64_t pixels;
  // The path, bands and chunks (frame/plan.h); the per-pixel buffers hold
  // the largest band.
  FramePlan plan;
  // One pass over the triangles, or one per chunk, each with its jobs per band.
  struct Pass {
    BufferRange tris, shade, vertices, corners;
    uint32_t count, id_begin, id_end, tri_base, vertex_base;
    std::vector<std::pair<const Buffer*, uint32_t>> jobs;  // per band: the buffer, the job count
  };
  std::vector<Pass> passes;
  FrameImages banded;  // with several bands, the images gathered band by band
  BufferSet buffers;
  Buffer *tris, *shade, *vertices, *materials, *lights, *corners, *zbuf, *color, *aov, *image, *counters, *runs,
      *tile_entries, *tile_tris, *segs, *line_jobs, *edges, *tri_faces, *lbuf, *shadow_maps, *shadow_texels, *textures,
      *texels, *points, *point_colors;
  std::vector<Buffer*> shadow_tris, shadow_jobs, shadow_tiles, shadow_tile_tris;  // per shadow frame
  std::vector<std::shared_ptr<Buffer>> held;  // the renderer's kept buffers this frame reads
  uint32_t tiles_per_subgroup = 1;            // on the tile path (GpuRenderer::set_shade_passes)
  static constexpr uint32_t kStamps = kMaxStages + 1;
  VkQueryPool queries = VK_NULL_HANDLE;
  Prepared(Context& c, const Frame& frame, bool a, bool col, std::shared_ptr<BufferPool> pool)
      : ctx(c), f(frame), aovs(a), write_color(col), buffers(c, std::move(pool)) {}
  ~Prepared() {
    if (queries) vkDestroyQueryPool(ctx.device, queries, nullptr);
  }
};

}  // namespace vks

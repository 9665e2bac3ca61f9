// How a frame is rendered, decided once for every backend: the path (tiles
// or raster), the bands of rows and the chunks of triangles. The GPU's
// prepare and run and the CPU reference read this plan and decide nothing.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "frame/bands.h"
#include "frame/frame.h"

namespace vks {

// The tile path (shaders/shared/tiles.h) shades each tile's listed triangles
// in one kernel; the raster path rasterizes raster jobs into a z-buffer, then
// classifies and shades the covered pixels.
enum class RenderPath { tiles, raster };

struct PlanLimits {
  uint64_t binding = UINT64_MAX;      // bytes one buffer binding may hold
  uint64_t pixel_bytes = 8;           // the widest per-pixel buffer: z-buffer 8, color 16, AOVs 24
  uint64_t band_pixels = 1ull << 24;  // pixels per band at most (a submit each, for a GPU watchdog)
  bool tile_path = true;              // whether the tile path may be taken
};

struct RowBand {
  int row0 = 0, rows = 0;
};

struct FramePlan {
  RenderPath path = RenderPath::raster;
  int band_rows = 0;                // rows per band (the last may hold fewer)
  std::vector<RowBand> bands;       // they cover the image; one: the whole of it
  std::vector<Chunk> chunks;        // empty: every triangle in one pass
  std::span<const RasterJob> jobs;  // the raster path's jobs: the frame's, or `made`
  std::vector<RasterJob> made;      // a tile-path frame's jobs, where it is rasterized after all

  FramePlan() = default;
  FramePlan(FramePlan&&) = default;  // `jobs` may point into `made`: moved, never copied
  FramePlan& operator=(FramePlan&&) = default;
  bool tiled() const { return path == RenderPath::tiles; }
};

// The tile path where the limits allow it, the frame has tile lists
// (build_frame makes them where it draws no lines and the lists are short),
// its image fits one band and its triangle buffers one binding each; else the
// raster path, its jobs cut into bands of rows and chunks of triangles where
// the buffers would exceed one binding. Throws where not even one image row or
// 64 triangles fit.
FramePlan plan_frame(const Frame& frame, const PlanLimits& limits);

// The CPU reference's plan: the raster path, one band, one pass.
inline FramePlan reference_plan(const Frame& frame) { return plan_frame(frame, {.tile_path = false}); }

}  // namespace vks

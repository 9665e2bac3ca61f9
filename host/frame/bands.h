// Frames beyond one storage-buffer binding (128 MiB on lavapipe, the least
// Vulkan allows). Images are rendered in bands of rows: each band has its own
// z-buffer, color and AOV rows, and the raster jobs cut to those rows. The
// triangles are split into chunks: each chunk binds a window of the shading
// records, raster records, corners and vertices, rasterizes its own jobs into
// the common z-buffer, and shades the pixels whose id it owns.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "frame/frame.h"

namespace vks {

struct Band {
  int row0 = 0, rows = 0;
  std::vector<RasterJob> jobs;  // the jobs cut to rows [row0, row0 + rows)
};

// Rows per band so that width x rows x bytes_per_pixel stays within `limit`
// bytes (the whole height when it fits); throws when not even one row fits.
int band_rows(int width, int height, uint64_t bytes_per_pixel, uint64_t limit);

// The bands of `rows` rows covering `height` (the last may be shorter), each
// with the jobs that touch it, in their order.
std::vector<Band> split_into_bands(std::span<const RasterJob> jobs, int height, int rows);

// A chunk of the frame's triangles: shading records [first, end) (ids first + 1
// to end), the run of raster records they own inside the window [tri_base,
// tri_end), their vertices inside [vertex_base, vertex_end), and their jobs
// with `tri` counted from tri_base. Windows start on multiples of 64 elements,
// so that their byte offsets are multiples of 256, the most any device asks
// of minStorageBufferOffsetAlignment.
struct Chunk {
  uint32_t first = 0, end = 0;
  uint32_t tri_base = 0, tri_end = 0;
  uint32_t vertex_base = 0, vertex_end = 0;
  std::vector<RasterJob> jobs;
};

// Whether every triangle buffer of the frame, with `job_count` raster jobs, fits `limit` bytes.
bool fits_one_binding(const Frame& frame, size_t job_count, uint64_t limit);

// No chunks when every triangle buffer fits `limit` bytes; otherwise chunks
// whose windows each fit (raster records and `jobs`, the frame's raster jobs
// (raster_jobs), in id order, as build_frame makes them). Throws when 64
// triangles cannot be made to fit.
std::vector<Chunk> split_into_chunks(const Frame& frame, std::span<const RasterJob> jobs, uint64_t limit);

}  // namespace vks

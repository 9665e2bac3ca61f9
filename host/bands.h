// Images larger than one storage-buffer binding (128 MiB on lavapipe, the
// least Vulkan allows) are rendered in bands of rows: each band has its own
// z-buffer, color and AOV rows, and the raster jobs cut to those rows.
#pragma once
#include <cstdint>
#include <vector>

#include "frame.h"

namespace vks {

struct Band {
  int row0 = 0, rows = 0;
  std::vector<RasterJob> jobs;  // the frame's jobs cut to rows [row0, row0 + rows)
};

// Rows per band so that width x rows x bytes_per_pixel stays within `limit`
// bytes (the whole height when it fits); throws when not even one row fits.
int band_rows(int width, int height, uint64_t bytes_per_pixel, uint64_t limit);

// The bands of `rows` rows covering the frame (the last may be shorter), each
// with the jobs that touch it, in the frame's order.
std::vector<Band> split_into_bands(const Frame& frame, int rows);

}  // namespace vks

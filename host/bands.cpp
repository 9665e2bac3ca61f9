#include "bands.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vks {

int band_rows(int width, int height, uint64_t bytes_per_pixel, uint64_t limit) {
  const uint64_t row = uint64_t(width) * bytes_per_pixel;
  if (row > limit)
    throw std::runtime_error("one image row of " + std::to_string(width) + " pixels needs " + std::to_string(row) +
                             " bytes, more than the " + std::to_string(limit) + " the device binds");
  return int(std::min<uint64_t>(uint64_t(height), limit / row));
}

std::vector<Band> split_into_bands(const Frame& f, int rows) {
  std::vector<Band> bands;
  for (int row0 = 0; row0 < f.height; row0 += rows) bands.push_back({row0, std::min(rows, f.height - row0), {}});
  for (const RasterJob& job : f.jobs) {
    const int first = std::max(job.row_begin, 0) / rows, last = std::min(job.row_end, f.height - 1) / rows;
    for (int b = first; b <= last; ++b) {
      RasterJob cut = job;
      cut.row_begin = std::max(job.row_begin, bands[b].row0);
      cut.row_end = std::min(job.row_end, bands[b].row0 + bands[b].rows - 1);
      if (cut.row_begin <= cut.row_end) bands[b].jobs.push_back(cut);
    }
  }
  return bands;
}

}  // namespace vks

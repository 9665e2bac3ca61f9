#include "frame/bands.h"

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

std::vector<Band> split_into_bands(std::span<const RasterJob> jobs, int height, int rows) {
  std::vector<Band> bands;
  for (int row0 = 0; row0 < height; row0 += rows) bands.push_back({row0, std::min(rows, height - row0), {}});
  for (const RasterJob& job : jobs) {
    const int first = std::max(job.row_begin, 0) / rows, last = std::min(job.row_end, height - 1) / rows;
    for (int b = first; b <= last; ++b) {
      RasterJob cut = job;
      cut.row_begin = std::max(job.row_begin, bands[b].row0);
      cut.row_end = std::min(job.row_end, bands[b].row0 + bands[b].rows - 1);
      if (cut.row_begin <= cut.row_end) bands[b].jobs.push_back(cut);
    }
  }
  return bands;
}

// Whether `triangles` shading records and lit corners, `raster` raster records,
// `vertices` vertices and `jobs` raster jobs each fit `limit` bytes.
static bool triangle_buffers_fit(uint64_t triangles, uint64_t raster, uint64_t vertices, uint64_t jobs,
                                 uint64_t limit) {
  auto fits = [limit](uint64_t count, uint64_t bytes) { return count * bytes <= limit; };
  return fits(triangles, sizeof(TriShade)) && fits(triangles, sizeof(Corners)) && fits(raster, sizeof(RasterTri)) &&
         fits(vertices, sizeof(Vertex)) && fits(jobs, sizeof(RasterJob));
}

bool fits_one_binding(const Frame& f, size_t job_count, uint64_t limit) {
  return triangle_buffers_fit(f.shade.size(), f.tris.size(), f.vertices.size(), job_count, limit);
}

std::vector<Chunk> split_into_chunks(const Frame& f, std::span<const RasterJob> jobs, uint64_t limit) {
  if (fits_one_binding(f, jobs.size(), limit)) return {};
  const uint32_t n = uint32_t(f.shade.size());
  auto down64 = [](uint32_t i) { return i / 64 * 64; };
  // The raster records of ids below `id`, and the jobs of raster records below `t`.
  auto tris_before = [&](uint32_t id) {
    return uint32_t(
        std::lower_bound(f.tris.begin(), f.tris.end(), id, [](const RasterTri& t, uint32_t v) { return t.id < v; }) -
        f.tris.begin());
  };
  auto jobs_before = [&](uint32_t t) {
    return uint32_t(
        std::lower_bound(jobs.begin(), jobs.end(), t, [](const RasterJob& j, uint32_t v) { return j.tri < v; }) -
        jobs.begin());
  };
  const uint32_t most = std::max<uint32_t>(64, down64(uint32_t(std::min<uint64_t>(limit / sizeof(TriShade), n))));
  std::vector<Chunk> chunks;
  for (uint32_t first = 0; first < n;) {
    for (uint32_t size = std::min(most, n - first);;) {
      Chunk c;
      c.first = first, c.end = first + size;
      const uint32_t t0 = tris_before(c.first + 1);
      c.tri_base = down64(t0), c.tri_end = tris_before(c.end + 1);
      uint32_t vmin = UINT32_MAX, vmax = 0;
      for (uint32_t t = c.first; t < c.end; ++t)
        for (uint32_t v : {f.shade[t].v0, f.shade[t].v1, f.shade[t].v2})
          vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      c.vertex_base = down64(vmin), c.vertex_end = vmax + 1;
      const uint32_t j0 = jobs_before(t0), j1 = jobs_before(c.tri_end);
      if (triangle_buffers_fit(c.end - c.first, c.tri_end - c.tri_base, c.vertex_end - c.vertex_base, j1 - j0, limit)) {
        c.jobs.assign(jobs.begin() + j0, jobs.begin() + j1);
        for (RasterJob& j : c.jobs) j.tri -= c.tri_base;
        chunks.push_back(std::move(c));
        first += size;
        break;
      }
      const uint32_t half = std::max<uint32_t>(64, down64(size / 2));
      if (half >= size)
        throw std::runtime_error("triangles " + std::to_string(first) + " to " + std::to_string(first + size) +
                                 " need more than the " + std::to_string(limit) +
                                 " bytes the device binds (their vertices or raster jobs lie too far apart)");
      size = half;
    }
  }
  return chunks;
}

}  // namespace vks

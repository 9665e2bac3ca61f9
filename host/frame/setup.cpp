#include "frame/setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "frame/frame.h"
#include "util/parallel.h"

namespace vks {

namespace {

// The one body of both setup_triangle overloads, inlined into each: called
// from one into the other, the corners went through memory (the depth
// frames' setup took a fifth longer).
[[gnu::always_inline]] inline bool set_up(const DeviceCorner& a, const DeviceCorner& b, const DeviceCorner& c, uint id,
                                          RasterTri& out) {
  int64_t x[3] = {a.x, b.x, c.x}, y[3] = {a.y, b.y, c.y};
  double z[3] = {a.z, b.z, c.z};
  int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
  if (area2 == 0) return false;
  if (area2 < 0) {  // canonical orientation: positive edge functions inside
    std::swap(x[1], x[2]), std::swap(y[1], y[2]), std::swap(z[1], z[2]);
    area2 = -area2;
  }
  double dx1 = double(x[1] - x[0]), dy1 = double(y[1] - y[0]);
  double dx2 = double(x[2] - x[0]), dy2 = double(y[2] - y[0]);
  double dz1 = z[1] - z[0], dz2 = z[2] - z[0];
  out.x0 = int(x[0]), out.y0 = int(y[0]);
  out.x1 = int(x[1]), out.y1 = int(y[1]);
  out.x2 = int(x[2]), out.y2 = int(y[2]);
  out.z0 = float(z[0]);
  out.dzdx = float((dz1 * dy2 - dz2 * dy1) / double(area2));
  out.dzdy = float((dx1 * dz2 - dx2 * dz1) / double(area2));
  out.id = id;
  return true;
}

}  // namespace

bool setup_triangle(const DeviceCorner& a, const DeviceCorner& b, const DeviceCorner& c, uint id, RasterTri& out) {
  return set_up(a, b, c, id, out);
}

bool setup_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c, uint id, int width, int height,
                    RasterTri& out) {
  return set_up(device_corner(a, width, height), device_corner(b, width, height), device_corner(c, width, height), id,
                out);
}

void make_jobs(const RasterTri& t, uint index, int width, int height, std::vector<RasterJob>& jobs) {
  const PixelBox b = pixel_box(t, width, height);
  if (b.c0 > b.c1 || b.r0 > b.r1) return;
  int rows = std::max(1, RASTER_JOB_PIXELS / (b.c1 - b.c0 + 1));
  for (int r = b.r0; r <= b.r1; r += rows) jobs.push_back({index, r, std::min(r + rows - 1, b.r1), b.c0, b.c1});
}

void make_raster_jobs(const Frame& f, std::vector<RasterJob>& jobs) {
  jobs.clear();
  std::vector<std::vector<RasterJob>> block_jobs(max_blocks());
  const size_t blocks = parallel_blocks(f.tris.size(), [&](size_t b, size_t begin, size_t end) {
    std::vector<RasterJob> mine;  // filled here, not in the vector beside the other block's
    mine.reserve(end - begin);
    for (size_t i = begin; i < end; ++i) make_jobs(f.tris[i], uint(i), f.width, f.height, mine);
    block_jobs[b] = std::move(mine);
  });
  for (size_t b = 0; b < blocks; ++b) jobs.insert(jobs.end(), block_jobs[b].begin(), block_jobs[b].end());
}

}  // namespace vks

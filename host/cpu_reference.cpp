#include "cpu_reference.h"

#include <chrono>

namespace vks {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Calls fn(x, y, tri) for every pixel of every job's spans, as raster.comp does.
template <class Fn>
void for_each_fragment(const Frame& f, Fn&& fn) {
  for (const RasterJob& job : f.jobs) {
    const RasterTri& t = f.tris[job.tri];
    for (int y = job.row_begin; y <= job.row_end; ++y) {
      int xl, xr;
      triangle_span(t, y, job.col_begin, job.col_end, xl, xr);
      for (int x = xl; x <= xr; ++x) fn(x, y, t);
    }
  }
}

}  // namespace

FrameImages render_cpu(const Frame& f) {
  FrameImages out;
  out.width = f.width, out.height = f.height;
  const size_t n = size_t(f.width) * size_t(f.height);

  auto t0 = Clock::now();
  out.zbuf.assign(n, 0);
  double t_clear = ms_since(t0);

  auto t1 = Clock::now();
  for_each_fragment(f, [&](int x, int y, const RasterTri& t) {
    uint64_t& z = out.zbuf[size_t(y) * f.width + x];
    z = std::max(z, depth_key(depth_at(t, x, y), t.id));
  });
  double t_raster = ms_since(t1);

  auto t2 = Clock::now();
  out.color.resize(n);
  for (size_t p = 0; p < n; ++p) {
    uint id = key_id(out.zbuf[p]);
    out.covered += id != 0;
    glm::vec2 ndc = pixel_ndc(int(p % f.width), int(p / f.width), f.width, f.height);
    glm::vec3 c = id ? headlight(f.shade[id - 1], ndc, f.eye) : f.background;
    out.color[p] = glm::vec4(c, 1.0f);
  }
  double t_shade = ms_since(t2);

  auto t3 = Clock::now();
  out.rgba8.resize(n);
  for (size_t p = 0; p < n; ++p) out.rgba8[p] = pack_srgb8(glm::vec3(out.color[p]));
  out.times = {{"clear", t_clear}, {"raster", t_raster}, {"shade", t_shade}, {"resolve", ms_since(t3)}};
  return out;
}

std::vector<uint32_t> coverage_count(const Frame& f) {
  std::vector<uint32_t> count(size_t(f.width) * size_t(f.height), 0);
  for_each_fragment(f, [&](int x, int y, const RasterTri&) { count[size_t(y) * f.width + x]++; });
  return count;
}

}  // namespace vks

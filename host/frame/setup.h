// Triangle setup: clip space -> device coordinates snapped to 8 subpixel bits
// (as Vulkan devices and lavapipe do), canonical orientation, the depth plane,
// and the raster jobs (bands of rows) of each triangle.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shaders/shared/raster.h"

namespace vks {

// std::lrint in the default rounding mode (to nearest, ties to even), without
// its library call (the compiler inlines lrint only where it may skip errno):
// adding and subtracting 1.5 * 2^52 rounds any |v| < 2^51 to an integer.
inline int round_to_int(double v) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  if (!(std::abs(v) < 0x1p51)) return int(std::lrint(v));
  return int(int64_t((v + kShift) - kShift));
}

// The device coordinate of a clip-space x or y, computed in float exactly as
// Vulkan's viewport transform does (x/w * W/2 + W/2; y flipped so row 0 is the
// top), then rounded to 1/256 pixel. Inline: called for every vertex or
// corner set up.
inline int snap_x(float x, float w, int width) {
  float half = float(width) * 0.5f;
  float d = (x / w) * half + half;
  return round_to_int(double(d) * SUBPIXEL_ONE);
}

inline int snap_y(float y, float w, int height) {
  float half = float(height) * 0.5f;
  float d = (-y / w) * half + half;
  return round_to_int(double(d) * SUBPIXEL_ONE);
}

// A clip-space vertex in device coordinates: x and y snapped (snap_x,
// snap_y), z over w (NDC depth): what setup reads of a triangle's corners.
// Meaningful only in front of the eye (w > 0): setup converts only the
// corners of triangles inside the view volume.
struct DeviceCorner {
  int x, y;
  double z;
};
inline DeviceCorner device_corner(const glm::dvec4& clip, int width, int height) {
  const glm::vec4 c(clip);  // the precision a vertex shader output has
  return {snap_x(c.x, c.w, width), snap_y(c.y, c.w, height), double(c.z) / double(c.w)};
}

// Returns false for triangles that cover no pixel centre by construction
// (zero area after snapping).
bool setup_triangle(const DeviceCorner& a, const DeviceCorner& b, const DeviceCorner& c, uint id, RasterTri& out);
bool setup_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c, uint id, int width, int height,
                    RasterTri& out);
inline bool setup_triangle(const glm::dvec4 clip[3], uint id, int width, int height, RasterTri& out) {
  return setup_triangle(clip[0], clip[1], clip[2], id, width, height, out);
}

// The pixels whose centres lie inside t's box, clamped to the image: columns
// [c0, c1], rows [r0, r1]; empty (c0 > c1 or r0 > r1) where it holds none.
struct PixelBox {
  int c0, c1, r0, r1;
};
// Inline: the tile lists call it once per triangle (out of line, 4% of the host frame).
inline PixelBox pixel_box(const RasterTri& t, int width, int height) {
  // Pixel x is a candidate if its centre 256x + 128 lies within the box.
  auto first = [](int lo) { return int(floor_div_pos(int64_t(lo) - SUBPIXEL_HALF + SUBPIXEL_ONE - 1, SUBPIXEL_ONE)); };
  auto last = [](int hi) { return int(floor_div_pos(int64_t(hi) - SUBPIXEL_HALF, SUBPIXEL_ONE)); };
  return {std::max(first(std::min({t.x0, t.x1, t.x2})), 0), std::min(last(std::max({t.x0, t.x1, t.x2})), width - 1),
          std::max(first(std::min({t.y0, t.y1, t.y2})), 0), std::min(last(std::max({t.y0, t.y1, t.y2})), height - 1)};
}

// Appends the jobs of triangle `index`; none if its box misses every pixel centre.
void make_jobs(const RasterTri& t, uint index, int width, int height, std::vector<RasterJob>& jobs);

}  // namespace vks

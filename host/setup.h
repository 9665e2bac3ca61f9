// Triangle setup: clip space -> device coordinates snapped to 8 subpixel bits
// (as Vulkan devices and lavapipe do), canonical orientation, the depth plane,
// and the raster jobs (bands of rows) of each triangle.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "../shaders/shared/raster.h"

namespace vks {

// The device coordinate of a clip-space x or y, computed in float exactly as
// Vulkan's viewport transform does (x/w * W/2 + W/2; y flipped so row 0 is the
// top), then rounded to 1/256 pixel.
int snap_x(float x, float w, int width);
int snap_y(float y, float w, int height);

// Returns false for triangles that cover no pixel centre by construction
// (zero area after snapping).
bool setup_triangle(const glm::dvec4 clip[3], uint id, int width, int height, RasterTri& out);

// The pixels whose centres lie inside t's box, clamped to the image: columns
// [c0, c1], rows [r0, r1]; empty (c0 > c1 or r0 > r1) where it holds none.
struct PixelBox {
  int c0, c1, r0, r1;
};
PixelBox pixel_box(const RasterTri& t, int width, int height);

// Appends the jobs of triangle `index`; none if its box misses every pixel centre.
void make_jobs(const RasterTri& t, uint index, int width, int height, std::vector<RasterJob>& jobs);

}  // namespace vks

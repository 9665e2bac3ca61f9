// Clipping in homogeneous clip space (Sutherland-Hodgman) against the near and
// far planes and a guard band in x and y. Inside the guard band triangles are
// not clipped in x and y: the rasterizer's bounding box is clamped to the
// image instead, which keeps their coverage identical to the unclipped
// triangle's. Pieces keep the original triangle's id; attributes are
// interpolated later from the original triangle (perspective-correct in the
// shading pass), so a piece needs no copies of them.
#pragma once
#include <vector>

#include <glm/glm.hpp>

namespace vks {

// |x|, |y| <= GUARD_BAND * w keeps device coordinates within 2^23 subpixels for
// images up to 16384 pixels, so edge functions fit in 64 bits and depth offsets
// in a float's 24-bit mantissa.
constexpr double GUARD_BAND = 3.0;

// Outcode bits: the view volume's six planes, then the four guard-band planes.
enum : unsigned {
  OUT_LEFT = 1,
  OUT_RIGHT = 2,
  OUT_BOTTOM = 4,
  OUT_TOP = 8,
  OUT_NEAR = 16,
  OUT_FAR = 32,
  OUT_GUARD = 64 | 128 | 256 | 512,
  OUT_VIEW = 63,
  NEEDS_CLIP = OUT_NEAR | OUT_FAR | OUT_GUARD,
};

unsigned outcode(const glm::dvec4& v);

// Clips the triangle to the near, far and guard-band planes; returns the
// resulting convex polygon (empty if nothing is left).
std::vector<glm::dvec4> clip_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c);

// Clips the segment a-b to the same planes (Liang-Barsky in clip space);
// false if nothing is left.
bool clip_segment(glm::dvec4& a, glm::dvec4& b);

}  // namespace vks

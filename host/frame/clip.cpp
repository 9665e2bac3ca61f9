#include "frame/clip.h"

#include <algorithm>

namespace vks {
namespace {

// Signed distances; inside where >= 0. Vulkan's clip volume: -w <= x, y <= w,
// 0 <= z <= w (reversed depth: z = w is the near plane, z = 0 the far plane).
double plane_distance(int plane, const glm::dvec4& v) {
  const double g = GUARD_BAND;
  switch (plane) {
    case 0: return v.w - v.z;       // near
    case 1: return v.z;             // far
    case 2: return g * v.w + v.x;   // guard band left
    case 3: return g * v.w - v.x;   // right
    case 4: return g * v.w + v.y;   // bottom
    default: return g * v.w - v.y;  // top
  }
}

}  // namespace

unsigned outcode(const glm::dvec4& v) {
  unsigned code = 0;
  if (v.x < -v.w) code |= OUT_LEFT;
  if (v.x > v.w) code |= OUT_RIGHT;
  if (v.y < -v.w) code |= OUT_BOTTOM;
  if (v.y > v.w) code |= OUT_TOP;
  if (v.z > v.w) code |= OUT_NEAR;
  if (v.z < 0.0) code |= OUT_FAR;
  for (int p = 2; p < 6; ++p)
    if (plane_distance(p, v) < 0.0) code |= 64u << (p - 2);
  return code;
}

std::vector<glm::dvec4> clip_triangle(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c) {
  std::vector<glm::dvec4> poly{a, b, c}, next;
  for (int plane = 0; plane < 6 && !poly.empty(); ++plane) {
    next.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec4& p = poly[i];
      const glm::dvec4& q = poly[(i + 1) % poly.size()];
      double dp = plane_distance(plane, p), dq = plane_distance(plane, q);
      if (dp >= 0.0) next.push_back(p);
      if ((dp >= 0.0) != (dq >= 0.0)) next.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    poly.swap(next);
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

bool clip_segment(glm::dvec4& a, glm::dvec4& b) {
  double t0 = 0.0, t1 = 1.0;
  for (int plane = 0; plane < 6; ++plane) {
    double da = plane_distance(plane, a), db = plane_distance(plane, b);
    if (da < 0 && db < 0) return false;
    if (da < 0) t0 = std::max(t0, da / (da - db));
    if (db < 0) t1 = std::min(t1, da / (da - db));
  }
  if (t0 > t1) return false;
  glm::dvec4 a0 = a, d = b - a;
  a = a0 + d * t0;
  b = a0 + d * t1;
  return true;
}

}  // namespace vks

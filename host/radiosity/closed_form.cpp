#include "radiosity/closed_form.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "shaders/shared/raster.h"

namespace vks {

double point_polygon_form_factor(const glm::dvec3& x, const glm::dvec3& n, std::span<const glm::dvec3> polygon) {
  if (polygon.size() > kMaxPolygonCorners) throw std::invalid_argument("a form factor polygon of more than 8 corners");
  // Sutherland-Hodgman against the tangent plane: the part behind x is not
  // seen. One plane adds one corner at most; no allocation (this runs for
  // every receiver of every shot).
  std::array<glm::dvec3, kMaxPolygonCorners + 1> v;
  size_t count = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const glm::dvec3 a = polygon[k] - x, b = polygon[(k + 1) % polygon.size()] - x;
    const double da = glm::dot(n, a), db = glm::dot(n, b);
    if (da >= 0) v[count++] = a;
    if ((da < 0) != (db < 0)) v[count++] = a + (b - a) * (da / (da - db));
  }
  if (count < 3) return 0;
  // Each edge adds its angle seen from x times the cosine of its plane's
  // normal with n; corners on the tangent plane (a shared edge) are fine.
  double sum = 0;
  for (size_t k = 0; k < count; ++k) {
    const glm::dvec3 a = v[k], b = v[(k + 1) % count];
    const glm::dvec3 c = glm::cross(a, b);
    const double len = glm::length(c);
    if (len <= 0) continue;  // an edge through x or degenerate: no angle
    sum += std::atan2(len, glm::dot(a, b)) * glm::dot(n, c) / len;
  }
  return std::abs(sum) / (2 * 3.14159265358979323846);
}

PatchTriangles patch_triangles(const PatchScene& p) {
  PatchTriangles t;
  t.first.assign(p.patches.size(), 0);
  t.count.assign(p.patches.size(), 0);
  for (size_t k = p.tri_patch.size(); k-- > 0;) {
    t.first[p.tri_patch[k]] = uint32_t(k);
    ++t.count[p.tri_patch[k]];
  }
  return t;
}

double point_patch_form_factor(const PatchScene& p, const PatchTriangles& t, const glm::dvec3& x, const glm::dvec3& n,
                               uint32_t j) {
  if (glm::dot(x - p.patches[j].centroid, p.patches[j].normal) <= 0) return 0;
  double sum = 0;
  std::array<glm::dvec3, 3> tri;
  for (uint32_t k = t.first[j]; k < t.first[j] + t.count[j]; ++k) {
    for (int c = 0; c < 3; ++c) tri[c] = p.vertices[p.triangles[k][c]];
    sum += point_polygon_form_factor(x, n, tri);
  }
  return sum;
}

namespace {

// Whether the open segment from a to b crosses triangle (p0, p1, p2)
// (Moller-Trumbore, in double; touching at either end does not count).
bool segment_crosses(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& p0, const glm::dvec3& p1,
                     const glm::dvec3& p2) {
  const glm::dvec3 d = b - a, e1 = p1 - p0, e2 = p2 - p0, q = glm::cross(d, e2);
  const double det = glm::dot(e1, q);
  if (std::abs(det) < 1e-300) return false;  // parallel to the plane
  const glm::dvec3 s = a - p0;
  const double u = glm::dot(s, q) / det;
  if (u < 0 || u > 1) return false;
  const glm::dvec3 r = glm::cross(s, e1);
  const double v = glm::dot(d, r) / det;
  if (v < 0 || u + v > 1) return false;
  const double t = glm::dot(e2, r) / det;
  return t > 1e-9 && t < 1 - 1e-9;
}

}  // namespace

VisibilityScene::VisibilityScene(const PatchScene& scene, const std::vector<uint32_t>& tri_patch_of)
    : p(scene), tri_patch(tri_patch_of), t(patch_triangles(scene)) {
  for (const glm::uvec3& v : p.triangles) {
    const glm::dvec3 n = glm::cross(p.vertices[v.y] - p.vertices[v.x], p.vertices[v.z] - p.vertices[v.x]);
    planes.push_back(glm::dvec4(n, -glm::dot(n, p.vertices[v.x])));
  }
}

bool PointVisibility::crosses_patch(const glm::dvec3& c, uint32_t q) const {
  for (uint32_t k = s_.t.first[q]; k < s_.t.first[q] + s_.t.count[q]; ++k) {
    // Ends on one side of the triangle's plane (or on it): no crossing, and
    // no need for the full test, which most candidates would take otherwise.
    const glm::dvec4& plane = s_.planes[k];
    const double da = glm::dot(glm::dvec3(plane), view_.p) + plane.w, dc = glm::dot(glm::dvec3(plane), c) + plane.w;
    if ((da > 0 && dc > 0) || (da < 0 && dc < 0)) continue;
    const glm::uvec3 v = s_.p.triangles[k];
    if (segment_crosses(view_.p, c, s_.p.vertices[v.x], s_.p.vertices[v.y], s_.p.vertices[v.z])) return true;
  }
  return false;
}

bool PointVisibility::sees(uint32_t i, uint32_t j, const glm::dvec3& c) const {
  size_t face = 0;
  double best = -1e300, x = 0, y = 0;
  for (size_t k = 0; k < view_.faces.size(); ++k) {  // the face whose frustum holds c deepest
    const glm::dvec4 clip = view_.faces[k] * glm::dvec4(c, 1);
    if (clip.w <= 0) continue;
    const double fx = clip.x / clip.w, fy = clip.y / clip.w, margin = 1 - std::max(std::abs(fx), std::abs(fy));
    if (margin > best) best = margin, face = k, x = fx, y = fy;
  }
  if (best < -1e-9) return false;  // below the horizon
  const int width = view_.n, height = face == 0 ? view_.n : view_.n / 2;
  // The rasterizer's cells: x to the right, y down.
  const int col = std::clamp(int(std::floor((x + 1) / 2 * width)), 0, width - 1);
  const int row = std::clamp(int(std::floor((1 - y) / 2 * height)), 0, height - 1);
  std::array<uint32_t, 9> tested;  // neighbouring cells mostly see the same few patches
  size_t count = 0;
  for (int r = std::max(row - 1, 0); r <= std::min(row + 1, height - 1); ++r)
    for (int k = std::max(col - 1, 0); k <= std::min(col + 1, width - 1); ++k) {
      const uint64_t key = view_.items[face][size_t(r) * size_t(width) + size_t(k)];
      if (key == 0) continue;
      const uint32_t q = s_.tri_patch[key_id(key) - 1];
      if (q == i || q == j || std::find(tested.begin(), tested.begin() + count, q) != tested.begin() + count) continue;
      tested[count++] = q;
      if (crosses_patch(c, q)) return false;
    }
  return true;
}

}  // namespace vks

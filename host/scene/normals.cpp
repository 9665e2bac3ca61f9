// Polygons into triangles (the textbook's fan when convex, ear clipping when not),
// and vertex normals for meshes that bring none: each corner gets the
// area-weighted sum of the face normals around its vertex, counting only the
// faces within the crease angle of its own face, and vertices are shared again
// where their corners agree.
#include <cmath>
#include <algorithm>
#include <map>
#include <tuple>

#include "scene/mesh.h"

namespace vks {

namespace {

// The polygon in its own plane: each corner projected along the axis its
// (Newell) normal is largest on, oriented so that the polygon turns counter-clockwise.
std::vector<glm::dvec2> planar(const Mesh& m, const std::vector<unsigned>& poly) {
  glm::dvec3 n(0.0);
  for (size_t i = 0; i < poly.size(); ++i) {
    glm::dvec3 a(m.positions[poly[i]]), b(m.positions[poly[(i + 1) % poly.size()]]);
    n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const int axis = std::abs(n.x) >= std::abs(n.y) && std::abs(n.x) >= std::abs(n.z) ? 0
                   : std::abs(n.y) >= std::abs(n.z)                                 ? 1
                                                                                    : 2;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double flip = n[axis] < 0 ? -1.0 : 1.0;
  std::vector<glm::dvec2> out;
  for (unsigned i : poly) out.push_back({double(m.positions[i][u]), flip * double(m.positions[i][v])});
  return out;
}

double turn(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Ear clipping (for concave polygons): k - 2 triangles in the polygon's own
// winding; a degenerate rest (no ear left) is fanned.
std::vector<glm::uvec3> ear_clip(const std::vector<unsigned>& poly, const std::vector<glm::dvec2>& p) {
  std::vector<size_t> rest(poly.size());
  for (size_t i = 0; i < rest.size(); ++i) rest[i] = i;
  std::vector<glm::uvec3> tris;
  while (rest.size() > 3) {
    bool clipped = false;
    for (size_t k = 0; k < rest.size() && !clipped; ++k) {
      size_t a = rest[(k + rest.size() - 1) % rest.size()], b = rest[k], c = rest[(k + 1) % rest.size()];
      if (turn(p[a], p[b], p[c]) <= 0) continue;  // a reflex (or flat) corner is no ear
      bool empty = true;
      for (size_t q : rest) {
        // Corners where the polygon touches itself (a bridge to a hole) may repeat an ear's corner.
        if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
        if (turn(p[a], p[b], p[q]) >= 0 && turn(p[b], p[c], p[q]) >= 0 && turn(p[c], p[a], p[q]) >= 0) empty = false;
      }
      if (!empty) continue;
      tris.push_back({poly[a], poly[b], poly[c]});
      rest.erase(rest.begin() + long(k));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (size_t i = 1; i + 1 < rest.size(); ++i) tris.push_back({poly[rest[0]], poly[rest[i]], poly[rest[i + 1]]});
  return tris;
}

}  // namespace

void add_polygon(Mesh& m, const std::vector<unsigned>& polygon) {
  bool convex = true;
  if (polygon.size() > 3) {
    std::vector<glm::dvec2> p = planar(m, polygon);
    for (size_t i = 0; i < p.size() && convex; ++i)
      convex = turn(p[i], p[(i + 1) % p.size()], p[(i + 2) % p.size()]) >= 0;
    if (!convex) {
      for (const glm::uvec3& t : ear_clip(polygon, p)) m.triangles.push_back(t), m.tri_faces.push_back(m.face_count);
      ++m.face_count;
      return;
    }
  }
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {  // convex: the textbook's fan from vertex 0
    m.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
    m.tri_faces.push_back(m.face_count);
  }
  ++m.face_count;
}

void compute_normals(Mesh& m, float crease_degrees) {
  const size_t nt = m.triangles.size();
  std::vector<glm::dvec3> area_normal(nt);  // |cross| = twice the area: area weighting for free
  std::vector<std::vector<uint32_t>> around(m.positions.size());
  for (size_t t = 0; t < nt; ++t) {
    const glm::uvec3 tri = m.triangles[t];
    glm::dvec3 a(m.positions[tri.x]), b(m.positions[tri.y]), c(m.positions[tri.z]);
    area_normal[t] = glm::cross(b - a, c - a);
    for (unsigned v : {tri.x, tri.y, tri.z}) around[v].push_back(uint32_t(t));
  }
  const double cos_crease = std::cos(glm::radians(double(crease_degrees)));
  std::vector<glm::vec3> positions, normals, ods;
  std::vector<glm::vec2> uvs;
  auto copy = [&](unsigned v, glm::vec3 n) {  // vertex v of the old arrays as a new vertex
    positions.push_back(m.positions[v]), normals.push_back(n);
    if (!m.uvs.empty()) uvs.push_back(m.uvs[v]);
    if (!m.vertex_od.empty()) ods.push_back(m.vertex_od[v]);
  };
  std::map<std::tuple<unsigned, float, float, float>, unsigned> shared;
  for (size_t t = 0; t < nt; ++t) {
    glm::dvec3 own = area_normal[t];
    double own_len = glm::length(own);
    for (int k = 0; k < 3; ++k) {
      unsigned v = m.triangles[t][k];
      glm::dvec3 sum(0.0);
      for (uint32_t u : around[v]) {
        double len = glm::length(area_normal[u]);
        if (len == 0) continue;
        if (u == t || (own_len > 0 && glm::dot(own, area_normal[u]) >= cos_crease * own_len * len))
          sum += area_normal[u];
      }
      double len = glm::length(sum);
      glm::vec3 n = len > 0 ? glm::vec3(sum / len) : glm::vec3(0.0f);  // zero: the face normal is used
      auto key = std::make_tuple(v, n.x, n.y, n.z);
      auto [it, fresh] = shared.try_emplace(key, unsigned(positions.size()));
      if (fresh) copy(v, n);
      m.triangles[t][k] = it->second;
    }
  }
  std::map<unsigned, unsigned> line_vertex;  // line and point vertices keep no normal
  auto carry = [&](uint32_t& v) {
    auto [it, fresh] = line_vertex.try_emplace(v, unsigned(positions.size()));
    if (fresh) copy(v, glm::vec3(0.0f));
    v = it->second;
  };
  for (glm::uvec2& l : m.lines) carry(l.x), carry(l.y);
  for (uint32_t& p : m.points) carry(p);
  m.positions = std::move(positions);
  m.normals = std::move(normals);
  if (!m.uvs.empty()) m.uvs = std::move(uvs);
  if (!m.vertex_od.empty()) m.vertex_od = std::move(ods);
}

}  // namespace vks

// Vertex normals for meshes that bring none: each corner gets the
// area-weighted sum of the face normals around its vertex, counting only the
// faces within the crease angle of its own face, and vertices are shared again
// where their corners agree.
#include <cmath>
#include <map>
#include <tuple>

#include "mesh.h"

namespace vks {

void add_polygon(Mesh& m, const std::vector<unsigned>& polygon) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {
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
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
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
      if (fresh) {
        positions.push_back(m.positions[v]), normals.push_back(n);
        if (!m.uvs.empty()) uvs.push_back(m.uvs[v]);
      }
      m.triangles[t][k] = it->second;
    }
  }
  m.positions = std::move(positions);
  m.normals = std::move(normals);
  if (!m.uvs.empty()) m.uvs = std::move(uvs);
}

}  // namespace vks

#include "radiosity/patches.h"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace vks {
namespace {

struct Builder {
  PatchScene& out;
  double quantum;  // welding tolerance
  std::map<std::tuple<long long, long long, long long, int, int, int>, uint32_t> welded;

  uint32_t vertex(const glm::dvec3& p, const glm::dvec3& plane_normal) {
    auto q = [&](double v) { return (long long)std::llround(v / quantum); };
    auto qn = [](double v) { return int(std::lround(v * 100)); };  // about half a degree
    auto key = std::make_tuple(q(p.x), q(p.y), q(p.z), qn(plane_normal.x), qn(plane_normal.y), qn(plane_normal.z));
    auto [it, fresh] = welded.try_emplace(key, uint32_t(out.vertices.size()));
    if (fresh) out.vertices.push_back(p);
    return it->second;
  }

  // A patch of one or two triangles (given as corner positions).
  void patch(const std::vector<std::array<glm::dvec3, 3>>& tris, const Patch& proto) {
    Patch p = proto;
    glm::dvec3 weighted(0.0), normal(0.0);
    for (auto& t : tris) {
      glm::dvec3 c = glm::cross(t[1] - t[0], t[2] - t[0]);
      double a = glm::length(c) / 2;
      p.area += a;
      weighted += a * (t[0] + t[1] + t[2]) / 3.0;
      normal += c;
    }
    if (!(p.area > 0)) {
      ++out.skipped;
      return;
    }
    p.centroid = weighted / p.area;
    p.normal = glm::normalize(normal);
    const uint32_t index = uint32_t(out.patches.size());
    out.patches.push_back(p);
    for (auto& t : tris) {
      out.triangles.push_back({vertex(t[0], p.normal), vertex(t[1], p.normal), vertex(t[2], p.normal)});
      out.tri_patch.push_back(index);
    }
  }
};

double tri_area(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return glm::length(glm::cross(b - a, c - a)) / 2;
}

// How a face is split: a quad (v0, v1, v2, v3) into nu x nv cells, or a
// triangle into m x m (m = 2^levels) by midpoint subdivision.
struct Split {
  bool quad;
  int nu, nv, m;
};

Split plan(const std::vector<glm::dvec3>& f, double max_area) {
  const double h = std::sqrt(max_area);
  if (f.size() == 4) {
    int nu = std::max(1, int(std::ceil(std::max(glm::length(f[1] - f[0]), glm::length(f[2] - f[3])) / h)));
    int nv = std::max(1, int(std::ceil(std::max(glm::length(f[3] - f[0]), glm::length(f[2] - f[1])) / h)));
    return {true, nu, nv, 0};
  }
  int m = 1;
  while (tri_area(f[0], f[1], f[2]) / (double(m) * m) > max_area) m *= 2;
  return {false, 0, 0, m};
}

}  // namespace

PatchScene make_patches(const Scene& scene, double max_area, size_t max_patches) {
  if (!(max_area > 0) || !std::isfinite(max_area))
    throw std::invalid_argument("--max-patch-area must be a positive number");
  PatchScene out;
  const Bounds b = world_bounds(scene.meshes);
  out.extent = std::max(double(glm::length(b.hi - b.lo)), 1e-9);
  Builder builder{out, out.extent * 1e-7, {}};

  // The faces (polygons) of every object, as WC corner lists with their material.
  struct Face {
    std::vector<glm::dvec3> corners;  // 4: a quad; 3: a triangle
    uint32_t object, material;
  };
  std::vector<Face> faces;
  for (size_t o = 0; o < scene.meshes.size(); ++o) {
    const Mesh& m = scene.meshes[o];
    auto world = [&](unsigned v) { return glm::dvec3(m.model * glm::vec4(m.positions[v], 1.0f)); };
    auto material = [&](size_t t) { return m.tri_materials.empty() ? m.material : m.tri_materials[t]; };
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      const glm::uvec3 tri = m.triangles[t];
      // A fanned quad: two consecutive triangles (a, b, c), (a, c, d) of one face.
      bool quad = !m.tri_faces.empty() && t + 1 < m.triangles.size() && m.tri_faces[t] == m.tri_faces[t + 1] &&
                  (t + 2 >= m.triangles.size() || m.tri_faces[t + 2] != m.tri_faces[t]) &&
                  (t == 0 || m.tri_faces[t - 1] != m.tri_faces[t]) && m.triangles[t + 1].x == tri.x &&
                  m.triangles[t + 1].y == tri.z;
      if (quad) {
        faces.push_back(
            {{world(tri.x), world(tri.y), world(tri.z), world(m.triangles[t + 1].z)}, uint32_t(o), material(t)});
        ++t;
      } else {
        faces.push_back({{world(tri.x), world(tri.y), world(tri.z)}, uint32_t(o), material(t)});
      }
    }
  }
  size_t planned = 0;
  for (const Face& f : faces) {
    Split s = plan(f.corners, max_area);
    planned += s.quad ? size_t(s.nu) * s.nv : size_t(s.m) * s.m;
    if (planned > max_patches)
      throw std::invalid_argument("--max-patch-area " + std::to_string(max_area) + " makes more than " +
                                  std::to_string(max_patches) + " patches; choose a larger area");
  }

  for (const Face& f : faces) {
    const MaterialDef& md = scene.materials[f.material];
    Patch proto;
    proto.object = f.object;
    proto.emission = glm::dvec3(md.emission);
    proto.reflectance =
        md.reflectance ? glm::dvec3(*md.reflectance) : glm::dvec3(md.m.kd) * glm::dvec3(md.m.odr, md.m.odg, md.m.odb);
    Split s = plan(f.corners, max_area);
    const auto& c = f.corners;
    if (s.quad) {
      auto at = [&](int i, int j) {
        double u = double(i) / s.nu, v = double(j) / s.nv;
        return (1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3];
      };
      for (int j = 0; j < s.nv; ++j)
        for (int i = 0; i < s.nu; ++i)
          builder.patch({{at(i, j), at(i + 1, j), at(i + 1, j + 1)}, {at(i, j), at(i + 1, j + 1), at(i, j + 1)}},
                        proto);
    } else {
      auto at = [&](int i, int j) {
        return c[0] + (c[1] - c[0]) * (double(i) / s.m) + (c[2] - c[0]) * (double(j) / s.m);
      };
      for (int j = 0; j < s.m; ++j)
        for (int i = 0; i + j < s.m; ++i) {
          builder.patch({{at(i, j), at(i + 1, j), at(i, j + 1)}}, proto);
          if (i + j + 1 < s.m) builder.patch({{at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}}, proto);
        }
    }
  }
  return out;
}

}  // namespace vks

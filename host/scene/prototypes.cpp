#include "scene/prototypes.h"

#include <cmath>

namespace vks {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A (cols + 1) x (rows + 1) grid of vertices from a parametric surface
// f(u, v) -> {position, normal} with u, v in [0, 1] and dP/du x dP/dv along the
// outward normal, so that the two triangles per cell are counter-clockwise seen
// from outside. Cells that collapse to a point at a pole keep only their
// non-degenerate triangle.
template <class F>
void add_grid(Mesh& m, int cols, int rows, F&& f) {
  const unsigned base = unsigned(m.positions.size());
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      auto [p, n] = f(double(i) / cols, double(j) / rows);
      m.positions.push_back(glm::vec3(p));
      m.normals.push_back(glm::vec3(glm::normalize(n)));
      m.uvs.push_back({float(i) / cols, 1.0f - float(j) / rows});  // the image upright along v
    }
  auto at = [&](int i, int j) { return base + unsigned(j * (cols + 1) + i); };
  auto same = [&](unsigned a, unsigned b) { return m.positions[a] == m.positions[b]; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {  // each cell is one face (a quad, or a triangle at a pole)
      unsigned a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (!same(a, b)) m.triangles.push_back({a, b, c}), m.tri_faces.push_back(m.face_count);
      if (!same(c, d)) m.triangles.push_back({a, c, d}), m.tri_faces.push_back(m.face_count);
      ++m.face_count;
    }
}

struct PN {
  glm::dvec3 p, n;
};

// A disk of radius r at height y facing +y (up = true) or -y.
void add_disk(Mesh& m, int slices, double r, double y, bool up) {
  add_grid(m, slices, 1, [&](double u, double v) {
    double phi = 2 * kPi * (up ? u : 1 - u), rad = r * (1 - v);
    return PN{{rad * std::cos(phi), y, -rad * std::sin(phi)}, {0, up ? 1 : -1, 0}};
  });
}

}  // namespace

glm::ivec2 default_segments(PrototypeKind kind) {
  switch (kind) {
    case PrototypeKind::cube: return {1, 1};
    case PrototypeKind::sphere: return {32, 16};
    case PrototypeKind::cylinder:
    case PrototypeKind::cone: return {32, 1};
    case PrototypeKind::torus: return {48, 24};
    case PrototypeKind::plane: return {1, 1};
  }
  return {1, 1};
}

Mesh make_prototype(const Prototype& p) {
  Mesh m;
  glm::ivec2 seg = p.segments.x > 0 ? p.segments : default_segments(p.kind);
  const double r = p.radius, h = p.height;
  switch (p.kind) {
    case PrototypeKind::sphere:
      // u around y (counter-clockwise seen from above), v from the south pole up.
      add_grid(m, seg.x, seg.y, [&](double u, double v) {
        double phi = 2 * kPi * u, th = kPi * (1 - v);
        glm::dvec3 n(std::sin(th) * std::cos(phi), std::cos(th), -std::sin(th) * std::sin(phi));
        return PN{r * n, n};
      });
      break;
    case PrototypeKind::cylinder:
      add_grid(m, seg.x, seg.y, [&](double u, double v) {
        double phi = 2 * kPi * u;
        glm::dvec3 n(std::cos(phi), 0, -std::sin(phi));
        return PN{{r * n.x, h * v - h / 2, r * n.z}, n};
      });
      if (p.caps) add_disk(m, seg.x, r, h / 2, true), add_disk(m, seg.x, r, -h / 2, false);
      break;
    case PrototypeKind::cone:
      // Apex at +h/2, base radius r at -h/2; the lateral normal is (h cos, r, -h sin).
      add_grid(m, seg.x, seg.y, [&](double u, double v) {
        double phi = 2 * kPi * u;
        glm::dvec3 n(h * std::cos(phi), r, -h * std::sin(phi));
        double rad = r * (1 - v);
        return PN{{rad * std::cos(phi), h * v - h / 2, -rad * std::sin(phi)}, n};
      });
      if (p.caps) add_disk(m, seg.x, r, -h / 2, false);
      break;
    case PrototypeKind::torus:
      add_grid(m, seg.x, seg.y, [&](double u, double v) {
        double phi = 2 * kPi * u, th = 2 * kPi * v;
        glm::dvec3 ring(std::cos(phi), 0, -std::sin(phi));
        glm::dvec3 n = ring * std::cos(th) + glm::dvec3(0, std::sin(th), 0);
        return PN{ring * double(p.radii.x) + n * double(p.radii.y), n};
      });
      break;
    case PrototypeKind::plane:
      add_grid(m, seg.x, seg.y, [&](double u, double v) {
        return PN{{(u - 0.5) * p.size.x, 0, (0.5 - v) * p.size.y}, {0, 1, 0}};
      });
      break;
    case PrototypeKind::cube: {
      // Six faces, each its own grid so that the normals stay flat.
      const double s = p.size.x / 2;
      const glm::dvec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      for (const glm::dvec3& n : normals) {
        // Tangents with t1 x t2 = n keep the faces counter-clockwise from outside.
        glm::dvec3 t1 = std::abs(n.y) > 0 ? glm::dvec3(0, 0, n.y) : glm::dvec3(-n.z, 0, n.x);
        glm::dvec3 t2 = glm::cross(n, t1);
        add_grid(m, seg.x, seg.x, [&](double u, double v) {
          return PN{s * (n + (2 * u - 1) * t1 + (2 * v - 1) * t2), n};
        });
      }
      break;
    }
  }
  return m;
}

glm::dvec3 deform_point(const Deformation& d, const glm::dvec3& p) {
  const double k = d.kind == DeformKind::taper ? d.k : glm::radians(double(d.k));
  switch (d.kind) {
    case DeformKind::twist: {
      double c = std::cos(k * p.y), s = std::sin(k * p.y);
      return {p.x * c - p.z * s, p.y, p.x * s + p.z * c};
    }
    case DeformKind::taper: {
      double f = 1 + k * p.y;
      return {f * p.x, p.y, f * p.z};
    }
    case DeformKind::bend: {
      if (k == 0) return p;
      double R = 1 / k, c = std::cos(k * p.y), s = std::sin(k * p.y);
      return {R - (R - p.x) * c, (R - p.x) * s, p.z};
    }
  }
  return p;
}

glm::dmat3 deform_jacobian(const Deformation& d, const glm::dvec3& p) {
  const double k = d.kind == DeformKind::taper ? d.k : glm::radians(double(d.k));
  glm::dmat3 j(1.0);  // j[col][row]: column c holds the derivatives by x, y, z
  switch (d.kind) {
    case DeformKind::twist: {
      double c = std::cos(k * p.y), s = std::sin(k * p.y);
      j[0] = {c, 0, s};
      j[1] = {-k * (p.x * s + p.z * c), 1, k * (p.x * c - p.z * s)};
      j[2] = {-s, 0, c};
      break;
    }
    case DeformKind::taper: {
      double f = 1 + k * p.y;
      j[0] = {f, 0, 0};
      j[1] = {k * p.x, 1, k * p.z};
      j[2] = {0, 0, f};
      break;
    }
    case DeformKind::bend: {
      double c = std::cos(k * p.y), s = std::sin(k * p.y), g = 1 - k * p.x;
      j[0] = {c, -s, 0};
      j[1] = {g * s, g * c, 0};
      j[2] = {0, 0, 1};
      break;
    }
  }
  return j;
}

void deform(Mesh& m, const std::vector<Deformation>& steps) {
  for (const Deformation& d : steps)
    for (size_t i = 0; i < m.positions.size(); ++i) {
      glm::dvec3 p(m.positions[i]);
      if (!m.normals.empty()) {
        glm::dmat3 j = deform_jacobian(d, p);
        glm::dvec3 n = glm::transpose(glm::inverse(j)) * glm::dvec3(m.normals[i]);
        if (glm::determinant(j) < 0) n = -n;
        double len = glm::length(n);
        m.normals[i] = glm::vec3(len > 0 ? n / len : n);
      }
      m.positions[i] = glm::vec3(deform_point(d, p));
    }
}

}  // namespace vks

#include "frame/wireframe.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <tuple>

#include "frame/clip.h"
#include "frame/setup.h"

namespace vks {
namespace {

// An edge by the positions of its ends (in either order), so that faces with
// their own copies of a vertex (split normals, seams) still share the edge.
using Point = std::tuple<float, float, float>;
using EdgeKey = std::pair<Point, Point>;

EdgeKey key_of(const glm::vec3& a, const glm::vec3& b) {
  Point pa{a.x, a.y, a.z}, pb{b.x, b.y, b.z};
  return pa < pb ? EdgeKey{pa, pb} : EdgeKey{pb, pa};
}

struct Edge {
  unsigned a, b;  // vertex indices of its first occurrence
  uint face0 = 0, face1 = 0;
  bool visible = false;
};

void add_segment(const glm::dvec4& ca, const glm::dvec4& cb, uint edge, uint value, Frame& f) {
  glm::dvec4 a = ca, b = cb;
  if ((outcode(a) & outcode(b) & OUT_VIEW) || !clip_segment(a, b)) return;
  glm::vec4 fa(a), fb(b);  // the precision a vertex shader output has
  LineSeg s{};
  s.x0 = snap_x(fa.x, fa.w, f.width), s.y0 = snap_y(fa.y, fa.w, f.height);
  s.x1 = snap_x(fb.x, fb.w, f.width), s.y1 = snap_y(fb.y, fb.w, f.height);
  double z0 = double(fa.z) / fa.w, z1 = double(fb.z) / fb.w;
  int64_t da = line_x_major(s) ? int64_t(s.x1) - s.x0 : int64_t(s.y1) - s.y0;
  s.z0 = float(z0);
  s.dz = da != 0 ? float((z1 - z0) / double(da)) : 0.0f;
  s.edge = edge;
  s.value = value;
  int first, steps;
  line_range(s, first, steps);
  if (steps == 0) return;
  const uint index = uint(f.segs.size());
  f.segs.push_back(s);
  for (int i = 0; i < steps; i += LINE_JOB_STEPS)
    f.line_jobs.push_back({index, uint(i), uint(std::min(steps - i, LINE_JOB_STEPS))});
}

// A point primitive: the one pixel that holds it, as a segment of one step
// (its ends half a subpixel apart around the pixel centre's row).
void add_point(const glm::dvec4& c, uint edge, uint value, Frame& f) {
  if (outcode(c) != 0) return;
  glm::vec4 p(c);
  LineSeg s{};
  const int x = snap_x(p.x, p.w, f.width), y = snap_y(p.y, p.w, f.height);
  const int px = int(floor_div_pos(x, SUBPIXEL_ONE));
  if (px < 0 || px >= f.width || y < 0 || y >= f.height * SUBPIXEL_ONE) return;
  s.x0 = px * SUBPIXEL_ONE + SUBPIXEL_HALF, s.x1 = s.x0 + 1, s.y0 = s.y1 = y;
  s.z0 = p.z / p.w;
  s.edge = edge, s.value = value;
  f.line_jobs.push_back({uint(f.segs.size()), 0, 1});
  f.segs.push_back(s);
}

}  // namespace

void add_line_primitives(const Mesh& m, std::span<const glm::dvec4> clip, Frame& f) {
  const uint edge = uint(f.edges.size());  // no faces of their own: hidden by any face in front
  f.edges.push_back({0, 0});
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const glm::uvec2 l = m.lines[k];
    const uint value = LINE_MATERIAL + (m.line_materials.empty() ? m.material : m.line_materials[k]);
    if (l.x == l.y)
      add_point(clip[l.x], edge, value, f);
    else
      add_segment(clip[l.x], clip[l.y], edge, value, f);
  }
}

void add_edges(const Mesh& m, const std::vector<glm::dvec3>& world, const std::vector<glm::dvec3>& normals,
               std::span<const glm::dvec4> clip, bool cull, const glm::dvec4& eye_npc, uint first_face, Frame& f) {
  auto face_of = [&](size_t t) { return m.tri_faces.empty() ? uint(t) : m.tri_faces[t]; };
  // An edge of a triangle is a polygon edge unless another triangle of the
  // same face has it too (the diagonals of a fan).
  std::map<std::pair<uint, EdgeKey>, int> in_face;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      in_face[{face_of(t), key_of(m.positions[m.triangles[t][k]], m.positions[m.triangles[t][(k + 1) % 3]])}]++;

  std::map<EdgeKey, Edge> edges;
  std::vector<EdgeKey> order;  // first appearance, so edge ids follow the file
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::uvec3 tri = m.triangles[t];
    const bool front = normals.empty() && backface_e(world[tri.x], world[tri.y], world[tri.z], eye_npc) >= 0;
    for (int k = 0; k < 3; ++k) {
      unsigned a = tri[k], b = tri[(k + 1) % 3];
      EdgeKey key = key_of(m.positions[a], m.positions[b]);
      if (in_face[{face_of(t), key}] != 1) continue;
      auto [it, fresh] = edges.try_emplace(key, Edge{a, b});
      if (fresh) order.push_back(key);
      Edge& e = it->second;
      const uint face = first_face + face_of(t);
      if (e.face0 == 0)
        e.face0 = face;
      else if (e.face0 != face && e.face1 == 0)
        e.face1 = face;
      if (!cull)
        e.visible = true;
      else if (!normals.empty())
        e.visible |= backface_e(normals[a], world[a], eye_npc) >= 0 || backface_e(normals[b], world[b], eye_npc) >= 0;
      else
        e.visible |= front;
    }
  }
  for (const EdgeKey& key : order) {
    const Edge& e = edges[key];
    if (!e.visible) continue;
    const uint id = uint(f.edges.size());
    f.edges.push_back({e.face0, e.face1});
    add_segment(clip[e.a], clip[e.b], id, LINE_EDGE, f);
  }
}

}  // namespace vks

#include "frame/points.h"

#include <algorithm>

#include "frame/clip.h"
#include "frame/setup.h"
#include "util/parallel.h"

namespace vks {

void add_points(const Mesh& mesh, std::span<const glm::dvec4> clip, uint first_id, Frame& f) {
  const Material& m = f.materials[mesh.material];
  const glm::vec3 material_od(m.odr, m.odg, m.odb);
  PointColor* const colors = f.point_colors.data() + (first_id - f.point_id_base);
  std::vector<std::vector<PointSplat>> blocks(max_blocks());
  const size_t used = parallel_blocks(mesh.points.size(), [&](size_t b, size_t begin, size_t end) {
    std::vector<PointSplat> mine;  // filled here, not beside the other blocks'
    mine.reserve(end - begin);
    const int size = f.point_size;
    for (size_t k = begin; k < end; ++k) {
      const uint v = mesh.points[k];
      const glm::vec3 c = mesh.vertex_od.empty() ? material_od : mesh.vertex_od[v];
      colors[k] = {c.x, c.y, c.z, 0.0f};
      if (outcode(clip[v]) & OUT_VIEW) continue;
      const glm::vec4 p(clip[v]);  // the precision a vertex shader output has, as for triangles
      const int sx = snap_x(p.x, p.w, f.width), sy = snap_y(p.y, p.w, f.height);
      const float z = std::clamp(float(double(p.z) / double(p.w)), 0.0f, 1.0f);
      mine.push_back({point_origin(sx, size), point_origin(sy, size), z, first_id + uint(k)});
    }
    blocks[b] = std::move(mine);
  });
  for (size_t b = 0; b < used; ++b) f.points.insert(f.points.end(), blocks[b].begin(), blocks[b].end());
}

}  // namespace vks

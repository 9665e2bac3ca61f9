#include "reference/cpu_reference.h"

#include "util/clock.h"
#include "frame/plan.h"

#include "shaders/shared/texture_sample.h"

#include <chrono>

namespace vks {
namespace {

// Calls fn(x, y, tri) for every pixel of every job's spans, as raster.comp does.
template <class Fn>
void for_each_fragment(const Frame& f, Fn&& fn) {
  const FramePlan plan = reference_plan(f);
  for (const RasterJob& job : plan.jobs) {
    const RasterTri& t = f.tris[job.tri];
    for (int y = job.row_begin; y <= job.row_end; ++y) {
      int xl, xr;
      triangle_span(t, y, job.col_begin, job.col_end, xl, xr);
      for (int x = xl; x <= xr; ++x) fn(x, y, t);
    }
  }
}

// raster_lines.comp, one step at a time: the line buffer (1 where a line is drawn).
std::vector<uint32_t> raster_lines(const Frame& f, const std::vector<uint64_t>& zbuf) {
  std::vector<uint32_t> lbuf(size_t(f.width) * f.height, 0);
  const bool hidden = f.wireframe != Wireframe::lines;
  for (const LineJob& job : f.line_jobs) {
    const LineSeg& s = f.segs[job.seg];
    const bool xm = line_x_major(s);
    int first, steps;
    line_range(s, first, steps);
    for (uint i = job.first; i < job.first + job.count; ++i) {
      int x, y;
      float z;
      line_pixel(s, first, int(i), x, y, z);
      for (int k = 0; k < f.line_width; ++k) {
        int off = k - (f.line_width - 1) / 2;
        int px = xm ? x : x + off, py = xm ? y + off : y;
        if (px < 0 || py < 0 || px >= f.width || py >= f.height) continue;
        size_t p = size_t(py) * f.width + px;
        if (hidden) {
          uint id = key_id(zbuf[p]);
          const uint face = id != 0 && id < f.point_id_base ? f.tri_faces[id - 1] : 0u;
          if (!line_visible(z, zbuf[p], face, f.edges[s.edge])) continue;
        }
        lbuf[p] = std::max(lbuf[p], s.value);
      }
    }
  }
  return lbuf;
}

}  // namespace

// light_corners.comp, one triangle at a time.
static std::vector<Corners> light_corners(const Frame& f, const GroupedLights& lights) {
  std::vector<Corners> corners = f.given_corners;
  corners.resize(f.shade.size());
  auto light_of = [&](uint i) { return lights.lights[i]; };
  for (size_t t = 0; t < f.shade.size(); ++t) {
    const TriShade& tri = f.shade[t];
    if (tri.shading == SHADING_PHONG || tri.shading == SHADING_GIVEN) continue;
    const Vertex v[3] = {f.vertices[tri.v0], f.vertices[tri.v1], f.vertices[tri.v2]};
    const Material m = corner_material(f.materials[tri.material]);
    const glm::vec3 face = face_normal(v[0], v[1], v[2]);
    for (int i = 0; i < 3; ++i) {
      glm::vec3 p = vertex_position(v[i]);
      glm::vec3 a = direction_to_eye(f.eye, p);
      const Material mi = tri.vertex_od != 0 ? with_vertex_od(m, vertex_od(v[i])) : m;
      glm::vec3 n = facing_normal(mi, vertex_normal(v[i], face), a);
      glm::vec3 c;
      SUM_LIGHTS(c, light_of, lights.groups, mi, p, n, a);
      for (int k = 0; k < 3; ++k) corners[t].c[3 * i + k] = c[k];
    }
  }
  return corners;
}

// Pass 1 of the shadows: every map rasterized into one buffer.
static std::vector<uint64_t> rasterize_shadow_maps(const Frame& f) {
  std::vector<uint64_t> texels;
  for (const Frame& sf : f.shadow_frames) {
    std::vector<uint64_t> z = rasterize(sf);
    texels.insert(texels.end(), z.begin(), z.end());
  }
  return texels;
}

FrameImages render_cpu(const Frame& f, bool aovs) {
  FrameImages out;
  out.width = f.width, out.height = f.height;
  const size_t n = size_t(f.width) * size_t(f.height);

  auto t1 = Clock::now();
  out.zbuf = rasterize(f);
  double t_raster = ms_since(t1);

  auto tl = Clock::now();
  std::vector<uint32_t> lbuf;
  if (!f.segs.empty()) lbuf = raster_lines(f, out.zbuf);
  out.lines = lbuf;
  double t_lines = ms_since(tl);

  auto t2 = Clock::now();
  std::vector<Corners> corners;
  const GroupedLights lights = group_lights(f.lights, f.highlights);
  if (has_corners(f)) corners = light_corners(f, lights);
  double t_corners = ms_since(t2);

  auto ts = Clock::now();
  std::vector<uint64_t> shadow_texels = rasterize_shadow_maps(f);
  double t_shadows = ms_since(ts);
  auto fetch = [&](uint i) { return uint(shadow_texels[i] >> 32); };  // the depth bits
  auto visibility = [&](const Light& l, uint, glm::vec3 p, glm::vec3 normal) {
    const ShadowMap& m = f.shadow_maps[shadow_map_of(l.shadow_map - 1, l.shadow_maps, glm::vec3(l.px, l.py, l.pz), p)];
    glm::vec3 to_light;
    incident_light(l, p, to_light);
    float v;
    SHADOW_VISIBILITY(v, m, p, glm::dot(normal, to_light), fetch);
    return v;
  };

  // shade.comp, one pixel at a time.
  auto t3 = Clock::now();
  out.color.resize(n);
  out.rgba8.resize(n);
  if (aovs) out.aovs.assign(n, AovTexel{});
  auto light_of = [&](uint i) { return lights.lights[i]; };
  const TextureInfo* textures = f.textures.data();
  const uint* texels = f.texels ? f.texels->data() : nullptr;
  for (size_t p = 0; p < n; ++p) {
    uint id = key_id(out.zbuf[p]);
    out.covered += id != 0;
    glm::vec3 c = f.background;
    const bool show_solid = f.wireframe == Wireframe::off || f.wireframe == Wireframe::overlay;
    if (!f.points.empty() && id >= f.point_id_base) {  // a point: its color, unlit
      const PointColor& pc = f.point_colors[id - f.point_id_base];
      c = glm::vec3(pc.r, pc.g, pc.b);
      if (aovs) out.aovs[p] = AovTexel{0.0f, 0.0f, 0.0f, c.x, c.y, c.z};
    } else if (id != 0 && show_solid) {
      const TriShade& t = f.shade[id - 1];
      glm::vec2 ndc = pixel_ndc(int(p % f.width), int(p / f.width), f.width, f.height);
      glm::vec3 w = perspective_barycentrics(t, ndc);
      Material m = f.materials[t.material];
      const Vertex &v0 = f.vertices[t.v0], &v1 = f.vertices[t.v1], &v2 = f.vertices[t.v2];
      SurfacePoint s = surface_point(v0, v1, v2, w);
      if (has_maps(m)) {
        glm::vec3 dw_dx, dw_dy;
        barycentric_steps(t, ndc, uint(f.width), uint(f.height), dw_dx, dw_dy);
        apply_maps(m, s.n, v0, v1, v2, w, dw_dx, dw_dy, textures, texels);
      }
      const glm::vec3 modulation = corner_modulation(m);  // lit corners took their vertices' colors already
      if (t.vertex_od != 0) m = with_vertex_od(m, vertex_od(v0) * w.x + vertex_od(v1) * w.y + vertex_od(v2) * w.z);
      glm::vec3 a = direction_to_eye(f.eye, s.p);
      glm::vec3 nf = facing_normal(m, s.n, a);
      if (t.shading == SHADING_PHONG) {
        SUM_LIGHTS_VIS(c, light_of, lights.groups, m, s.p, nf, a, visibility);
      } else {
        c = corner_shading(t.shading, corners[id - 1], w) * modulation;
      }
      if (aovs) out.aovs[p] = AovTexel{nf.x, nf.y, nf.z, m.odr, m.odg, m.odb};
    }
    if (!lbuf.empty() && lbuf[p])
      c = lbuf[p] == LINE_EDGE ? f.line_color : albedo(f.materials[lbuf[p] - LINE_MATERIAL]);
    out.color[p] = glm::vec4(c, 1.0f);
    out.rgba8[p] = pack_srgb8(tone_map(c, f.exposure, f.tonemap));
  }
  out.shadow_texels = std::move(shadow_texels);
  out.times = {{"raster", t_raster},
               {"shadows", t_shadows},
               {"lines", t_lines},
               {"corners", t_corners},
               {"shade", ms_since(t3)}};
  return out;
}

std::vector<uint64_t> rasterize(const Frame& f) {
  std::vector<uint64_t> zbuf(size_t(f.width) * size_t(f.height), 0);
  for_each_fragment(f, [&](int x, int y, const RasterTri& t) {
    uint64_t& z = zbuf[size_t(y) * f.width + x];
    z = std::max(z, depth_key(depth_at(t, x, y), t.id));
  });
  // raster_points.comp, one point at a time.
  for (const PointSplat& s : f.points)
    for (int j = 0; j < f.point_size; ++j)
      for (int i = 0; i < f.point_size; ++i) {
        const int x = s.x0 + i, y = s.y0 + j;
        if (x < 0 || y < 0 || x >= f.width || y >= f.height || !point_covers(i, j, f.point_size, f.point_shape))
          continue;
        uint64_t& z = zbuf[size_t(y) * f.width + x];
        z = std::max(z, depth_key(s.z, s.id));
      }
  return zbuf;
}

std::vector<uint32_t> coverage_count(const Frame& f) {
  std::vector<uint32_t> count(size_t(f.width) * size_t(f.height), 0);
  for_each_fragment(f, [&](int x, int y, const RasterTri&) { count[size_t(y) * f.width + x]++; });
  return count;
}

}  // namespace vks

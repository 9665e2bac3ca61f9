#include "frame/frame.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "util/clock.h"
#include "frame/frame_stages.h"
#include "frame/shadows.h"
#include "frame/tiles.h"

namespace vks {
namespace {

// The records of one triangle (or point) each keep their memory from frame to
// frame, as in a render loop.
void take_records(Frame& f, Frame& reuse) {
  f.vertices = std::move(reuse.vertices), f.shade = std::move(reuse.shade), f.tri_faces = std::move(reuse.tri_faces);
  f.tris = std::move(reuse.tris), f.jobs = std::move(reuse.jobs);
  f.jobs.clear();
  f.point_colors = std::move(reuse.point_colors), f.points = std::move(reuse.points);
  f.points.clear();
}

// The geometry stages, the same for camera and depth frames (frame_stages.h).
void run_geometry(const std::vector<Mesh>& meshes, const FrameView& view, bool records, const PassOptions& options,
                  Frame& f) {
  FrameBuilder builder(meshes, view, records, f);
  builder.classify_objects();
  for (size_t m = 0; m < meshes.size(); ++m) builder.add_mesh(m, options);
  builder.clip_crossing();
  f.stats.host = {
      {"transform", builder.transform_ms()}, {"cull+setup", builder.cull_ms()}, {"clip", builder.clip_ms()}};
}

// The tile path's lists where the frame draws no lines (frame/tiles.h), else
// the raster jobs: a frame on the tile path has none (the frame plan makes
// them where it is rasterized after all).
void bin_triangles(Frame& f, Frame& reuse) {
  const auto t0 = Clock::now();
  if (f.segs.empty() && f.points.empty()) {                                      // points and lines are rasterized
    f.tiles = std::move(reuse.tiles), f.tile_tris = std::move(reuse.tile_tris);  // resized, as the records
    tile_frame(f, kTileMeanListMax);
  }
  const double tiles_ms = ms_since(t0);
  const auto t1 = Clock::now();
  if (f.tiles.empty()) make_raster_jobs(f, f.jobs);
  f.stats.host.push_back({"jobs", ms_since(t1)});
  f.stats.host.push_back({"tiles", tiles_ms});
}

void count_records(Frame& f) {
  FrameStats& st = f.stats;
  st.rasterized = f.tris.size();
  st.jobs = f.jobs.size();
  st.tiles = f.tiles.size(), st.tiles_shaded = tiles_with_triangles(f), st.tile_entries = f.tile_tris.size();
  st.tiles_preloaded = st.tiles_shaded - f.tiles_in_group[TILE_LISTED_SEVERAL];
  st.edges = f.edges.size();
  st.line_segments = f.segs.size();
  st.points_in = f.point_colors.size(), st.points_drawn = f.points.size();
}

// The texture records the materials index, which the kernels must never read past.
void attach_textures(const FrameSettings& s, Frame& f) {
  const size_t texture_count = s.textures ? s.textures->infos.size() : 0;
  for (const Material& m : s.materials)
    if (m.texture > texture_count || m.bump > texture_count)
      throw std::invalid_argument("a material names texture " + std::to_string(std::max(m.texture, m.bump)) + " of " +
                                  std::to_string(texture_count));
  if (!s.textures) return;
  f.textures = s.textures->infos;
  for (TextureInfo& t : f.textures) t.max_aniso = uint(s.max_anisotropy);
  f.texels = std::shared_ptr<const std::vector<uint32_t>>(s.textures, &s.textures->texels);
}

void copy_settings(const FrameSettings& s, Frame& f) {
  f.width = s.width, f.height = s.height;
  f.background = s.background;
  f.eye = glm::vec4(eye_homogeneous(s.camera));
  f.materials = s.materials;
  f.lights = s.lights;
  f.exposure = s.exposure;
  f.tonemap = s.tonemap;
  f.wireframe = s.wireframe;
  f.line_color = s.line_color;
  f.line_width = s.line_width;
  f.point_size = s.point_size;
  f.point_shape = s.point_shape;
}

}  // namespace

Frame build_frame(const std::vector<Mesh>& meshes, const FrameSettings& s, Frame reuse) {
  Frame f;
  take_records(f, reuse);
  copy_settings(s, f);
  const glm::dmat4 clip_from_world =
      projection_matrix(s.camera, double(s.width) / double(s.height)) * view_matrix(s.camera);
  f.clip_from_world = glm::mat4(clip_from_world);
  run_geometry(meshes, make_view(clip_from_world, s.width, s.height), true,
               {s.cull, s.wireframe, s.shading, s.force_shading}, f);
  bin_triangles(f, reuse);
  if (!f.given_corners.empty()) f.given_corners.resize(f.shade.size());
  count_records(f);
  attach_textures(s, f);
  const auto t0 = Clock::now();
  add_shadow_maps(meshes, s.shadows, f, s.keep_shadow_maps);
  f.stats.host.push_back({"shadows", ms_since(t0)});
  return f;
}

Frame build_depth_frame(const std::vector<Mesh>& meshes, const DepthView& v) {
  Frame f;
  f.width = v.width, f.height = v.height;
  const FrameView view = make_view(v.clip_from_world, v.width, v.height);
  f.eye = glm::vec4(view.eye_npc.w != 0 ? view.eye_npc / view.eye_npc.w : view.eye_npc);
  f.clip_from_world = glm::mat4(v.clip_from_world);
  run_geometry(meshes, view, false, {v.cull, Wireframe::off, Shading::phong, false}, f);
  const auto t0 = Clock::now();
  if (!v.tiles || !tile_frame(f, kTileMeanListMax)) make_raster_jobs(f, f.jobs);
  f.stats.host.push_back({"jobs", ms_since(t0)});
  count_records(f);
  return f;
}

std::vector<uint32_t> object_first_ids(const std::vector<Mesh>& meshes) {
  std::vector<uint32_t> first;
  uint32_t id = 1;
  for (const Mesh& m : meshes) first.push_back(id), id += uint32_t(m.triangles.size());
  first.push_back(id);  // one past the last mesh's triangles: the first point's
  for (const Mesh& m : meshes) first.push_back(id), id += uint32_t(m.points.size());
  first.push_back(id);
  return first;
}

uint32_t object_of(const std::vector<uint32_t>& first_ids, uint32_t id) {
  if (id == 0 || first_ids.size() < 2 || id >= first_ids.back()) return 0;
  const size_t meshes = first_ids.size() / 2 - 1;
  // The triangles' part of the table, or the points'.
  const auto part = first_ids.begin() + (id < first_ids[meshes] ? 0 : long(meshes) + 1);
  return uint32_t(std::upper_bound(part, part + long(meshes) + 1, id) - part);
}

}  // namespace vks

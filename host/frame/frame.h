// A frame: what the host's half of the viewing pipeline (textbook ch. 19) hands to
// either backend. MC -> WC -> clip space, per-object box culling, back-face
// culling by the textbook's NPC test, homogeneous clipping, snapping and setup.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frame/camera.h"
#include "scene/mesh.h"
#include "scene/texture.h"
#include "shaders/shared/lines.h"
#include "shaders/shared/points.h"
#include "shaders/shared/raster.h"
#include "shaders/shared/shade.h"
#include "shaders/shared/shadow.h"
#include "shaders/shared/tiles.h"

namespace vks {

enum class Cull { back, none };

// Textbook 17.3: off (solid only), lines (all edges by the back-face rule, no
// depth test), hidden (hidden-line removal against the solid faces, which are
// not shown), overlay (the visible edges over the shaded picture).
enum class Wireframe { off, lines, hidden, overlay };

struct ShadowSettings {
  bool enabled = true;
  int resolution = 2048;       // texels per side (each of a point light's six faces too)
  float bias_constant = 1.5f;  // texels
  float bias_slope = 1.5f;     // texels times tan(angle of incidence)
  int pcf = 1;                 // (2 pcf + 1)^2 samples
};

struct FrameSettings {
  int width = 800, height = 600;
  Camera camera;
  Cull cull = Cull::back;
  glm::vec3 background{0.1f, 0.1f, 0.12f};
  Shading shading = Shading::phong;  // for objects without their own mode
  bool force_shading = false;        // --shading: every object in `shading`
  std::vector<Material> materials{default_material()};
  std::vector<Light> lights;
  float exposure = 1.0f;  // linear scale before the tone map
  uint tonemap = TONEMAP_CLAMP;
  Wireframe wireframe = Wireframe::off;
  glm::vec3 line_color{1.0f};  // linear RGB
  int line_width = 1;          // pixels across (1 is exact)
  int point_size = 1;          // point primitives' pixels across
  uint point_shape = POINT_SQUARE;
  ShadowSettings shadows;
  // The shadow maps of the frame before hold for this one (the same lights,
  // settings and geometry where it was): their records are made again, their
  // depth frames are not built, and the GPU path keeps their texels.
  bool keep_shadow_maps = false;
  std::shared_ptr<const TextureSet> textures;  // what the materials' texture indices point at
  int max_anisotropy = 1;                      // 1: trilinear filtering; more: anisotropic probes

  static Material default_material() {
    // docs/scene-format.md's defaults: ka 0.1, kd 0.7, ks 0.2, Od 0.8, Os 1, Oe 20.
    Material m{0.1f, 0.7f, 0.2f, 0.8f, 0.8f, 0.8f, 1.0f, 1.0f, 1.0f, 20.0f};
    m.bump_scale = m.proc_scale = m.uv_scale_s = m.uv_scale_t = 1.0f;
    return m;
  }
};

struct StageTime {
  std::string name;
  double ms;
};

struct FrameStats {
  uint64_t triangles_in = 0;
  uint64_t culled_box = 0;       // in objects whose box lies outside the view volume
  uint64_t culled_backface = 0;  // the textbook's NPC z-component test
  uint64_t culled_outside = 0;   // triangles outside the view volume in partly visible objects
  uint64_t clipped = 0;          // triangles that crossed a clip plane
  uint64_t pieces = 0;           // triangles the clipped ones became
  uint64_t rasterized = 0;       // triangles and pieces sent to the rasterizer
  uint64_t jobs = 0;             // raster jobs (bands of rows; 0 on the tile path)
  uint64_t tiles = 0;            // the tile path's tiles (0: the raster path)
  uint64_t tiles_shaded = 0;     // of them, those a triangle may cover
  uint64_t tile_entries = 0;     // triangles listed, summed over the tiles
  uint64_t tiles_preloaded = 0;  // tiles listing 1 to TILE_PRELOAD_MAX triangles
  uint64_t edges = 0;            // edges drawn (wireframe)
  uint64_t line_segments = 0;    // after clipping
  uint64_t points_in = 0;        // point primitives
  uint64_t points_drawn = 0;     // of them, inside the view volume
  std::vector<StageTime> host;   // host stage times
};

constexpr uint kNoMaterial = ~0u;  // Frame::shared_material: none, or several

struct Frame {
  int width = 0, height = 0;
  glm::vec3 background{0.0f};
  glm::vec4 eye{0.0f};  // homogeneous WC eye (w = 0: parallel camera)
  glm::mat4 clip_from_world{1.0f};
  std::vector<RasterTri> tris;  // after setup, possibly several per original triangle
  std::vector<RasterJob> jobs;  // bands of rows of `tris`; none on the tile path (raster_jobs)
  // The tile path (shaders/shared/tiles.h), where no line is drawn and the
  // tiles' lists are short enough (host/frame/tiles.h; else empty): every tile of
  // the image, grouped by the number of triangles listed, those in tile_tris
  // (indices into `tris`); tiles_in_group[g] counts group g's tiles.
  std::vector<TileEntry> tiles;
  std::array<uint32_t, TILE_GROUPS> tiles_in_group{};
  std::vector<uint32_t> tile_tris;
  std::vector<Vertex> vertices;  // WC, of every object not culled by its box
  std::vector<TriShade> shade;   // per original triangle, indexed by id - 1
  std::vector<Material> materials;
  // The material of every triangle the frame shades where they share one
  // (the kernels then load it once, SHADE_FEATURE_ONE_MATERIAL), else kNoMaterial.
  uint shared_material = kNoMaterial;
  std::vector<Light> lights;
  bool needs_corners = false;  // some triangle is shaded flat or Gouraud
  bool highlights = false;     // some lit triangle's material has ks != 0 (lighting.h: lit_term)
  bool vertex_od = false;      // some lit triangle takes its vertices' Od (vertex colors)
  // Corner colors given by the host (SHADING_GIVEN: radiosity), else empty.
  std::vector<Corners> given_corners;
  float exposure = 1.0f;
  uint tonemap = TONEMAP_CLAMP;
  // Wireframe: segments and their jobs, the faces beside each edge, and the
  // face of every original triangle (indexed by id - 1; 0 where culled by box).
  Wireframe wireframe = Wireframe::off;
  std::vector<LineSeg> segs;
  std::vector<LineJob> line_jobs;
  std::vector<EdgeFaces> edges;
  std::vector<uint> tri_faces;
  glm::vec3 line_color{1.0f};
  int line_width = 1;
  // Point primitives (shaders/shared/points.h): the splats of those inside
  // the view volume, and every point's color, indexed by id - point_id_base
  // (the ids after every triangle's: 1 + the frame's triangle count).
  std::vector<PointSplat> points;
  std::vector<PointColor> point_colors;
  uint point_id_base = 1;
  int point_size = 1;
  uint point_shape = POINT_SQUARE;
  // Shadow maps (textbook 18.3): one raster-only frame each, their texels one
  // buffer of z-buffer keys in map order.
  std::vector<ShadowMap> shadow_maps;
  std::vector<Frame> shadow_frames;  // none where the maps are kept
  bool shadow_maps_kept = false;     // FrameSettings::keep_shadow_maps
  // Textures (textbook 18.4): their records and the texel buffer they index.
  std::vector<TextureInfo> textures;
  std::shared_ptr<const std::vector<uint32_t>> texels;
  FrameStats stats;
};

// What a backend produces for a frame: the z-buffer (depth|inverted id keys),
// the linear color, the normal and albedo AOVs (if asked for), the 8-bit sRGB
// image, the covered-pixel count, and the backend's stage times.
struct FrameImages {
  int width = 0, height = 0;
  std::vector<uint64_t> zbuf;
  std::vector<glm::vec4> color;
  std::vector<AovTexel> aovs;
  std::vector<uint32_t> lines;  // the line buffer (1 = line pixel), in wireframe modes
  std::vector<uint32_t> rgba8;
  std::vector<uint64_t> shadow_texels;  // the shadow maps' z-buffers, if asked for
  uint64_t covered = 0;
  std::vector<StageTime> times;
};

// A frame's per-pixel buffers where they lie: FrameImages' own, or the
// device's where the host sees them (GpuRenderer::in_place); null: none.
struct PixelViews {
  const uint64_t* zbuf = nullptr;
  const glm::vec4* color = nullptr;
  const AovTexel* aovs = nullptr;
};
// Those of `in_place` it has, else im's own.
inline PixelViews views_of(const FrameImages& im, const PixelViews& in_place = {}) {
  auto at = [](const auto* mapped, const auto& v) { return mapped ? mapped : v.empty() ? nullptr : v.data(); };
  return {at(in_place.zbuf, im.zbuf), at(in_place.color, im.color), at(in_place.aovs, im.aovs)};
}

// A camera frame: every record the backends shade. `reuse`: a frame built
// before, whose largest buffers (vertices, shading and raster records, jobs)
// keep their memory for this one, as in a render loop.
Frame build_frame(const std::vector<Mesh>& meshes, const FrameSettings& settings, Frame reuse = {});

// A depth frame: raster records and jobs alone, for the z-buffer of a shadow
// map or a hemicube face, seen through a projection of its own.
struct DepthView {
  int width = 0, height = 0;
  glm::dmat4 clip_from_world{1.0};
  Cull cull = Cull::back;
  // The tile path's lists instead of raster jobs where the tiles list few
  // enough triangles (tiles.h: tile_frame); a shadow map's, not a hemicube's.
  bool tiles = false;
};
Frame build_depth_frame(const std::vector<Mesh>& meshes, const DepthView& view);

// The raster jobs of f.tris (setup.h: make_jobs) into `jobs`, in raster-record order.
void make_raster_jobs(const Frame& f, std::vector<RasterJob>& jobs);

// The maps the frame's materials use, as SHADE_FEATURE_* bits (with
// SHADE_FEATURE_MAPS where there is any): 0 if no material takes its color or
// normal from a map.
uint map_features(const Frame& frame);

// Whether some triangle takes its color from corners: lit ones (flat, Gouraud)
// or given ones (radiosity).
// Instance segmentation: the first triangle id of each mesh, in scene order
// (ids count every mesh's triangles one after another, from 1), one past the
// last, then the same for the points (their ids follow the triangles'); and
// the object an id shows: 1 + its mesh's index, 0 for the background.
std::vector<uint32_t> object_first_ids(const std::vector<Mesh>& meshes);
uint32_t object_of(const std::vector<uint32_t>& first_ids, uint32_t id);

inline bool has_corners(const Frame& f) { return f.needs_corners || !f.given_corners.empty(); }

// The tile path's tiles that list a triangle (they come first in f.tiles).
inline uint32_t tiles_with_triangles(const Frame& f) { return uint32_t(f.tiles.size()) - f.tiles_in_group[0]; }

// shade.comp's specialization constants in constant_id order: what the frame
// needs of it (SHADE_FEATURE_*), what it writes (SHADE_WRITE_*, SHADE_SHOW_*),
// the light groups (group_lights: their ends, whether any highlight), the shadow filter's radius and
// the passes of a group over the run list (shade.h).
std::vector<uint32_t> shade_constants(const Frame& frame, const LightGroups& lights, uint outputs, uint passes);

// The textbook's back-face test (17.1): the plane (n, -n.a) dotted with the eye,
// which in NPC is (0, 0, 1, 0); pulled back to WC that is the column
// inverse(P V) * (0, 0, 1, 0). e >= 0 is a front face.
// Inline: the vertex and triangle passes call it per vertex or triangle.
inline double backface_e(const glm::dvec3& n, const glm::dvec3& a, const glm::dvec4& eye_npc_in_wc) {
  return glm::dot(glm::dvec4(n, -glm::dot(n, a)), eye_npc_in_wc);
}
inline double backface_e(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                         const glm::dvec4& eye_npc_in_wc) {
  return backface_e(glm::cross(b - a, c - a), a, eye_npc_in_wc);
}

}  // namespace vks

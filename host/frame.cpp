#include "frame.h"

#include <algorithm>
#include <chrono>
#include <span>
#include <stdexcept>
#include <string>

#include "clip.h"
#include "parallel.h"
#include "setup.h"
#include "shadows.h"
#include "tiles.h"
#include "wireframe.h"

namespace vks {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Where the object's box lies against the view volume (seed ch. 19: fully
// outside -> skipped, fully inside -> no clipping for any of its triangles).
enum class BoxClass { outside, inside, partial };

BoxClass classify_box(const Bounds& b, const glm::dmat4& clip_from_world) {
  unsigned all = ~0u, any = 0;
  for (int i = 0; i < 8; ++i) {
    glm::dvec3 p(i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z);
    unsigned code = outcode(clip_from_world * glm::dvec4(p, 1.0)) & OUT_VIEW;
    all &= code, any |= code;
  }
  if (all) return BoxClass::outside;  // every corner outside one plane
  return any ? BoxClass::partial : BoxClass::inside;
}

// The shading record of one triangle (see TriShade in shaders/shared/shade.h)
// but its barycentric planes, left zero: set_planes fills them in for the
// triangles that survive culling (half of a closed mesh's never reach a pixel).
// `shading` empty: the corner colors are given (SHADING_GIVEN).
TriShade shade_record(glm::uvec3 tri, uint vertex_offset, uint material, std::optional<Shading> shading) {
  const uint mode = !shading                     ? SHADING_GIVEN
                    : *shading == Shading::flat    ? SHADING_FLAT
                    : *shading == Shading::gouraud ? SHADING_GOURAUD
                                                   : SHADING_PHONG;
  return {vertex_offset + tri.x, vertex_offset + tri.y, vertex_offset + tri.z, material, mode};
}

void set_planes(TriShade& r, std::span<const glm::dvec4> clip, glm::uvec3 tri) {
  glm::dvec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const glm::dvec4& c = clip[tri[i]];
    v[i] = {c.x, c.y, c.w};
  }
  glm::dvec3 e[3] = {glm::cross(v[1], v[2]), glm::cross(v[2], v[0]), glm::cross(v[0], v[1])};
  // Only the ratios of the weights matter: scale them into float's comfortable range.
  double scale = 0;
  for (auto& r : e) scale = std::max({scale, std::abs(r.x), std::abs(r.y), std::abs(r.z)});
  for (auto& p : e) p = scale > 0 ? p / scale : p;
  r.e0x = float(e[0].x), r.e0y = float(e[0].y), r.e0z = float(e[0].z);
  r.e1x = float(e[1].x), r.e1y = float(e[1].y), r.e1z = float(e[1].z);
  r.e2x = float(e[2].x), r.e2y = float(e[2].y), r.e2z = float(e[2].z);
}

}  // namespace

// Seed 17.1: with vertex normals a face is a back face only if all of them face
// away (faces with mixed normals are drawn; `facing`: per vertex, whether its
// normal faces the eye, found once per vertex); without, its plane decides.
static bool is_back_face(glm::uvec3 tri, const std::vector<glm::dvec3>& world, const std::vector<uint8_t>& facing,
                         const glm::dvec4& eye_npc) {
  if (facing.empty()) return backface_e(world[tri.x], world[tri.y], world[tri.z], eye_npc) < 0;
  return !facing[tri.x] && !facing[tri.y] && !facing[tri.z];
}

uint map_features(const Frame& f) {
  uint features = 0;
  for (const Material& m : f.materials) {
    if (m.texture != 0) features |= SHADE_FEATURE_TEXTURE;
    if (m.texture != 0 && f.textures[m.texture - 1].max_aniso > 1) features |= SHADE_FEATURE_ANISO;
    if (m.procedural != PROC_NONE) features |= (1u << m.procedural) << SHADE_FEATURE_PROC_SHIFT;
    if (m.bump != 0) features |= SHADE_FEATURE_BUMP;
  }
  return features == 0 ? 0 : features | SHADE_FEATURE_MAPS;
}

std::vector<uint32_t> shade_constants(const Frame& f, const LightGroups& g, uint outputs, uint passes) {
  const bool phong = std::any_of(f.shade.begin(), f.shade.end(), [](const TriShade& t) { return t.shading == SHADING_PHONG; });
  const uint features = (f.shadow_maps.empty() ? 0u : SHADE_FEATURE_SHADOWS) | map_features(f) |
                        (phong ? SHADE_FEATURE_PHONG : 0u) | (has_corners(f) ? SHADE_FEATURE_CORNERS : 0u);
  const uint pcf = f.shadow_maps.empty() ? 0u : f.shadow_maps[0].pcf;  // one for all maps (shadow.h)
  for (const ShadowMap& m : f.shadow_maps)
    if (m.pcf != pcf) throw std::logic_error("shadow maps of one frame with different pcf radii");
  std::vector<uint32_t> constants{features, outputs};
  for (uint32_t c : light_group_constants(g)) constants.push_back(c);
  constants.push_back(pcf);
  constants.push_back(passes);
  return constants;
}

double backface_e(const glm::dvec3& n, const glm::dvec3& a, const glm::dvec4& eye_npc_in_wc) {
  return glm::dot(glm::dvec4(n, -glm::dot(n, a)), eye_npc_in_wc);
}

double backface_e(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                  const glm::dvec4& eye_npc_in_wc) {
  return backface_e(glm::cross(b - a, c - a), a, eye_npc_in_wc);
}

Frame build_frame(const std::vector<Mesh>& meshes, const FrameSettings& s, Frame reuse) {
  Frame f;
  f.vertices = std::move(reuse.vertices), f.shade = std::move(reuse.shade), f.tri_faces = std::move(reuse.tri_faces);
  f.tris = std::move(reuse.tris), f.jobs = std::move(reuse.jobs);
  f.vertices.clear(), f.shade.clear(), f.tri_faces.clear(), f.tris.clear(), f.jobs.clear();
  f.width = s.width, f.height = s.height;
  f.background = s.background;
  const glm::dmat4 clip_from_world = s.clip_from_world.value_or(
      projection_matrix(s.camera, double(s.width) / double(s.height)) * view_matrix(s.camera));
  const glm::dvec4 eye_npc = glm::inverse(clip_from_world) * glm::dvec4(0, 0, 1, 0);
  f.eye = s.clip_from_world ? glm::vec4(eye_npc.w != 0 ? eye_npc / eye_npc.w : eye_npc)
                            : glm::vec4(eye_homogeneous(s.camera));
  f.clip_from_world = glm::mat4(clip_from_world);
  f.materials = s.materials;
  f.lights = s.lights;
  f.exposure = s.exposure;
  f.tonemap = s.tonemap;
  f.wireframe = s.wireframe;
  f.line_color = s.line_color;
  f.line_width = s.line_width;
  const bool solid = s.wireframe != Wireframe::lines;  // lines alone need no faces
  uint first_face = 1;
  FrameStats& st = f.stats;

  // A triangle that survived culling: its vertices in `clip` (every object's
  // clip-space vertices, one after the other) and its id; a piece that
  // clipping made carries its own vertices.
  struct Candidate {
    uint v[3];
    uint id;
  };
  struct Piece {
    glm::dvec4 v[3];
    uint id;
  };
  std::vector<Candidate> direct, to_clip;
  std::vector<Piece> pieces;

  // Transform and cull, per object. Each stage is one pass over the object's
  // vertices or triangles, spread over the CPU's cores (parallel.h), so that
  // its time is measured once.
  double t_transform = 0, t_cull = 0;
  uint id = 1;
  std::vector<glm::dvec3> world, world_n;
  std::vector<uint8_t> facing;  // per vertex with a normal: it faces the eye
  std::vector<glm::dvec4> clip;
  size_t total_triangles = 0, total_vertices = 0;
  for (const Mesh& mesh : meshes) total_triangles += mesh.triangles.size(), total_vertices += mesh.positions.size();
  clip.reserve(total_vertices);
  if (!s.raster_only) f.shade.reserve(total_triangles), f.tri_faces.reserve(total_triangles);
  direct.reserve(total_triangles);
  enum Verdict : uint8_t { kBackFace, kOutside, kDirect, kClip };
  std::vector<Verdict> verdicts;
  for (const Mesh& mesh : meshes) {
    auto t0 = Clock::now();
    st.triangles_in += mesh.triangles.size();
    const glm::dmat4 model(mesh.model);
    Bounds box;  // in MC; its corners go through the model matrix in classify_box
    for (auto& p : mesh.positions) box.add(p);
    const BoxClass where = classify_box(box, clip_from_world * model);
    const uint faces = mesh.tri_faces.empty() ? uint(mesh.triangles.size()) : mesh.face_count;
    if (where == BoxClass::outside) {  // skipped whole; its shading records are never read
      st.culled_box += mesh.triangles.size();
      f.shade.resize(f.shade.size() + mesh.triangles.size(), TriShade{});
      f.tri_faces.resize(f.tri_faces.size() + mesh.triangles.size(), 0);
      first_face += faces;
      id += uint(mesh.triangles.size());
      t_cull += ms_since(t0);
      continue;
    }
    auto t1 = Clock::now();
    const bool has_normals = !mesh.normals.empty();
    const glm::dmat3 normal_matrix = glm::inverse(glm::transpose(glm::dmat3(model)));
    world.resize(mesh.positions.size());
    world_n.resize(has_normals && !s.raster_only ? mesh.positions.size() : 0);
    facing.resize(world_n.size());
    const uint clip_base = uint(clip.size());
    clip.resize(clip_base + mesh.positions.size());
    const std::span<glm::dvec4> mesh_clip(clip.data() + clip_base, mesh.positions.size());
    const uint vertex_offset = uint(f.vertices.size());
    if (!s.raster_only) f.vertices.resize(vertex_offset + mesh.positions.size());
    parallel_for(mesh.positions.size(), [&](size_t i) {
      world[i] = glm::dvec3(model * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
      mesh_clip[i] = clip_from_world * glm::dvec4(world[i], 1.0);
      if (s.raster_only) return;
      glm::dvec3 n(0.0);
      if (has_normals) {
        n = normal_matrix * glm::dvec3(mesh.normals[i]);
        double len = glm::length(n);
        world_n[i] = n = len > 0 ? n / len : n;
        facing[i] = backface_e(n, world[i], eye_npc) >= 0;
      }
      const glm::vec2 st = mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i];
      const glm::vec3 mc = mesh.positions[i];
      f.vertices[vertex_offset + i] = {float(world[i].x), float(world[i].y), float(world[i].z),
                                       float(n.x), float(n.y), float(n.z), st.x, st.y, mc.x, mc.y, mc.z, 0.0f};
    });
    const Shading shading = s.force_shading ? s.shading : mesh.shading.value_or(s.shading);
    const bool given = !mesh.colors.empty();  // displayed as given, unlit (radiosity)
    f.needs_corners |= !s.raster_only && !given && shading != Shading::phong;
    if (given && !s.raster_only) {
      f.given_corners.resize(f.shade.size());
      for (const glm::uvec3& t : mesh.triangles) {
        Corners c;
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) c.c[3 * i + k] = mesh.colors[t[i]][k];
        f.given_corners.push_back(c);
      }
    }
    const size_t shade_base = f.shade.size();
    if (!s.raster_only) {  // the records' planes come with the verdicts below
      f.shade.resize(shade_base + mesh.triangles.size());
      f.tri_faces.resize(shade_base + mesh.triangles.size());
      parallel_for(mesh.triangles.size(), [&](size_t k) {
        uint material = mesh.tri_materials.empty() ? mesh.material : mesh.tri_materials[k];
        f.shade[shade_base + k] = shade_record(mesh.triangles[k], vertex_offset, material,
                                         given ? std::nullopt : std::optional<Shading>(shading));
        f.tri_faces[shade_base + k] = first_face + (mesh.tri_faces.empty() ? uint(k) : mesh.tri_faces[k]);
      });
      auto highlight = [&](uint m) { return f.materials[m].ks != 0.0f; };
      f.highlights |= !given && (mesh.tri_materials.empty() ? highlight(mesh.material)
                                 : std::any_of(mesh.tri_materials.begin(), mesh.tri_materials.end(), highlight));
    }
    const bool cull = s.cull == Cull::back && mesh.cull;
    if (s.wireframe != Wireframe::off)
      add_edges(mesh, world, world_n, mesh_clip, cull, eye_npc, first_face, f);
    if (!mesh.lines.empty() && !s.raster_only) add_line_primitives(mesh, mesh_clip, f);
    first_face += faces;
    auto t2 = Clock::now();
    t_cull += std::chrono::duration<double, std::milli>(t1 - t0).count();
    t_transform += std::chrono::duration<double, std::milli>(t2 - t1).count();

    // The verdicts in parallel, then the survivors in triangle order.
    verdicts.resize(solid ? mesh.triangles.size() : 0);
    auto verdict = [&](glm::uvec3 tri) {
      if (cull && is_back_face(tri, world, facing, eye_npc)) return kBackFace;
      if (where == BoxClass::inside) return kDirect;
      unsigned o0 = outcode(mesh_clip[tri.x]), o1 = outcode(mesh_clip[tri.y]), o2 = outcode(mesh_clip[tri.z]);
      return o0 & o1 & o2 & OUT_VIEW ? kOutside  // all three outside one plane of the view volume
             : (o0 | o1 | o2) & NEEDS_CLIP ? kClip
                                           : kDirect;
    };
    parallel_for(verdicts.size(), [&](size_t k) {
      const glm::uvec3 tri = mesh.triangles[k];
      verdicts[k] = verdict(tri);
      if (!s.raster_only && (verdicts[k] == kDirect || verdicts[k] == kClip))
        set_planes(f.shade[shade_base + k], mesh_clip, tri);
    });
    for (size_t k = 0; k < verdicts.size(); ++k) {
      const glm::uvec3 tri = mesh.triangles[k];
      if (verdicts[k] == kBackFace) ++st.culled_backface;
      if (verdicts[k] == kOutside) ++st.culled_outside;
      if (verdicts[k] == kDirect || verdicts[k] == kClip)
        (verdicts[k] == kClip ? to_clip : direct).push_back({{clip_base + tri.x, clip_base + tri.y, clip_base + tri.z}, id + uint(k)});
    }
    id += uint(mesh.triangles.size());
    t_cull += ms_since(t2);
  }

  auto t3 = Clock::now();
  st.clipped = to_clip.size();
  for (const Candidate& c : to_clip) {
    std::vector<glm::dvec4> poly = clip_triangle(clip[c.v[0]], clip[c.v[1]], clip[c.v[2]]);
    for (size_t k = 1; k + 1 < poly.size(); ++k) pieces.push_back({{poly[0], poly[k], poly[k + 1]}, c.id});
  }
  st.pieces = pieces.size();
  double t_clip = ms_since(t3);

  auto t4 = Clock::now();
  // In id order (both lists are): a chunk of triangles is then one run of
  // raster records and of jobs (host/bands.h).
  for (size_t a = 0, b = 0; a < direct.size() || b < pieces.size();) {
    const bool take_direct = b == pieces.size() || (a < direct.size() && direct[a].id < pieces[b].id);
    RasterTri rt;
    bool kept;
    if (take_direct) {
      const Candidate& c = direct[a++];
      const glm::dvec4 v[3] = {clip[c.v[0]], clip[c.v[1]], clip[c.v[2]]};
      kept = setup_triangle(v, c.id, s.width, s.height, rt);
    } else {
      kept = setup_triangle(pieces[b].v, pieces[b].id, s.width, s.height, rt);
      ++b;
    }
    if (kept) f.tris.push_back(rt);
  }
  for (size_t i = 0; i < f.tris.size(); ++i) make_jobs(f.tris[i], uint(i), s.width, s.height, f.jobs);
  const double t_setup = ms_since(t4);
  auto t6 = Clock::now();
  if (!s.raster_only && f.segs.empty()) tile_frame(f, kTileMeanListMax);
  if (!f.given_corners.empty()) f.given_corners.resize(f.shade.size());
  st.rasterized = f.tris.size();
  st.jobs = f.jobs.size();
  st.tiles = f.tiles.size(), st.tiles_shaded = tiles_with_triangles(f), st.tile_entries = f.tile_tris.size();
  st.tiles_preloaded = st.tiles_shaded - f.tiles_in_group[TILE_LISTED_SEVERAL];
  st.edges = f.edges.size();
  st.line_segments = f.segs.size();
  st.host = {{"transform", t_transform}, {"cull", t_cull}, {"clip", t_clip}, {"setup", t_setup},
             {"tiles", ms_since(t6)}};
  const size_t texture_count = s.textures ? s.textures->infos.size() : 0;
  for (const Material& m : s.materials)  // the kernels must never index past the texture records
    if (m.texture > texture_count || m.bump > texture_count)
      throw std::invalid_argument("a material names texture " + std::to_string(std::max(m.texture, m.bump)) +
                                  " of " + std::to_string(texture_count));
  if (!s.raster_only && s.textures) {
    f.textures = s.textures->infos;
    for (TextureInfo& t : f.textures) t.max_aniso = uint(s.max_anisotropy);
    f.texels = std::shared_ptr<const std::vector<uint32_t>>(s.textures, &s.textures->texels);
  }
  if (!s.raster_only) {
    auto t5 = Clock::now();
    add_shadow_maps(meshes, s.shadows, f);
    st.host.push_back({"shadows", ms_since(t5)});
  }
  return f;
}

}  // namespace vks

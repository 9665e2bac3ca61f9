#include "frame/frame.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "frame/clip.h"
#include "util/parallel.h"
#include "frame/setup.h"
#include "frame/shadows.h"
#include "frame/tiles.h"
#include "frame/wireframe.h"

namespace vks {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Where the object's box lies against the view volume (seed ch. 19: fully
// outside -> skipped, fully inside -> no clipping for any of its triangles).
enum class BoxClass { outside, inside, partial };

// What becomes of one triangle: culled as a back face or outside the view
// volume, set up as it is, or clipped first.
enum Verdict : uint8_t { kBackFace, kOutside, kDirect, kClip };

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

// The SHADING_* code of a triangle's record; none: the corner colors are
// given (SHADING_GIVEN).
uint shading_code(std::optional<Shading> shading) {
  return !shading                     ? SHADING_GIVEN
         : *shading == Shading::flat    ? SHADING_FLAT
         : *shading == Shading::gouraud ? SHADING_GOURAUD
                                        : SHADING_PHONG;
}

// The shading record of one triangle (see TriShade in shaders/shared/shade.h)
// but its barycentric planes, left zero: set_planes fills them in for the
// triangles that survive culling (half of a closed mesh's never reach a pixel).
// Written field by field in place: a record built aside and copied in stalls
// on store forwarding (a quarter of the triangle pass's time).
void set_record(TriShade& r, glm::uvec3 tri, uint vertex_offset, uint material, uint shading) {
  r.v0 = vertex_offset + tri.x, r.v1 = vertex_offset + tri.y, r.v2 = vertex_offset + tri.z;
  r.material = material;
  r.shading = shading;
  r.e0x = r.e0y = r.e0z = r.e1x = r.e1y = r.e1z = r.e2x = r.e2y = r.e2z = 0.0f;
  r.pad0 = r.pad1 = 0;
}

void set_planes(TriShade& r, std::span<const glm::dvec4> clip, glm::uvec3 tri) {
  glm::dvec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const glm::dvec4& c = clip[tri[i]];
    v[i] = {c.x, c.y, c.w};
  }
  glm::dvec3 e[3] = {glm::cross(v[1], v[2]), glm::cross(v[2], v[0]), glm::cross(v[0], v[1])};
  // Only the ratios of the weights matter: scale them into float's comfortable
  // range, by the power of two that brings the largest into [0.5, 1): exact,
  // and one multiply each (nine divides were a sixth of this pass).
  double largest = 0;
  for (auto& r : e) largest = std::max({largest, std::abs(r.x), std::abs(r.y), std::abs(r.z)});
  // From the bits (frexp and ldexp are library calls): largest's biased
  // exponent b, and 2^(1022 - b) built as the double of biased exponent 2045 - b.
  const uint64_t b = std::clamp<uint64_t>(std::bit_cast<uint64_t>(largest) >> 52, 1, 2044);
  const double scale = std::bit_cast<double>((2045 - b) << 52);
  for (auto& p : e) p *= scale;
  r.e0x = float(e[0].x), r.e0y = float(e[0].y), r.e0z = float(e[0].z);
  r.e1x = float(e[1].x), r.e1y = float(e[1].y), r.e1z = float(e[1].z);
  r.e2x = float(e[2].x), r.e2y = float(e[2].y), r.e2z = float(e[2].z);
}

}  // namespace

// The box of an object's MC vertices (its corners go through the model matrix
// in classify_box), over the CPU's cores.
static Bounds bounds_of(const std::vector<glm::vec3>& positions) {
  std::vector<Bounds> part(max_blocks());
  const size_t used = parallel_blocks(positions.size(), [&](size_t b, size_t begin, size_t end) {
    Bounds mine;  // kept here, not beside the other blocks' (a cache line each)
    for (size_t i = begin; i < end; ++i) mine.add(positions[i]);
    part[b] = mine;
  });
  Bounds box;
  for (size_t b = 0; b < used; ++b) box.add(part[b]);
  return box;
}

// Seed 17.1: with vertex normals a face is a back face only if all of them face
// away (faces with mixed normals are drawn; `facing`: per vertex, whether its
// normal faces the eye, found once per vertex); without (`facing` null), its
// plane decides.
static bool is_back_face(glm::uvec3 tri, const glm::dvec3* world, const uint8_t* facing, const glm::dvec4& eye_npc) {
  if (!facing) return backface_e(world[tri.x], world[tri.y], world[tri.z], eye_npc) < 0;
  return !facing[tri.x] && !facing[tri.y] && !facing[tri.z];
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
  // The records of one triangle each keep their size from frame to frame, so
  // resizing them below writes nothing: every element is written once.
  f.vertices = std::move(reuse.vertices), f.shade = std::move(reuse.shade), f.tri_faces = std::move(reuse.tri_faces);
  f.tris = std::move(reuse.tris), f.jobs = std::move(reuse.jobs);
  f.jobs.clear();
  size_t tris_used = 0;  // f.tris keeps its size until the end, so that growing it seldom writes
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

  // A triangle that crossed a clip plane: its vertices in `clip` (every
  // object's clip-space vertices, one after the other) and its id.
  struct Candidate {
    uint v[3];
    uint id;
  };
  // What one block of a mesh's triangles passes on, in triangle order (a
  // cache line of its own: the blocks are written side by side).
  struct alignas(64) TriBlock {
    std::vector<RasterTri> tris;  // set up, not clipped
    std::vector<Candidate> to_clip;
    uint64_t backface = 0, outside = 0;
  };
  std::vector<Candidate> to_clip;
  std::vector<TriBlock> blocks(max_blocks());

  // Transform, cull and set up, per object. Each stage is one pass over the
  // object's vertices or triangles, spread over the CPU's cores (parallel.h),
  // so that its time is measured once.
  auto t0 = Clock::now();
  std::vector<BoxClass> where(meshes.size());
  size_t total_triangles = 0, visible_vertices = 0;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const Mesh& mesh = meshes[m];
    where[m] = classify_box(bounds_of(mesh.positions), clip_from_world * glm::dmat4(mesh.model));
    total_triangles += mesh.triangles.size();
    if (where[m] != BoxClass::outside) visible_vertices += mesh.positions.size();
  }
  if (!s.raster_only) {
    f.vertices.resize(visible_vertices), f.shade.resize(total_triangles), f.tri_faces.resize(total_triangles);
  } else {
    f.vertices.clear(), f.shade.clear(), f.tri_faces.clear();
  }
  double t_transform = 0, t_cull = ms_since(t0);
  uint id = 1;
  std::vector<glm::dvec3> world, world_n;
  std::vector<uint8_t> facing;  // per vertex with a normal: it faces the eye
  // Not zero-filled first (a vector's resize would be 3% of the host frame):
  // each visible object's transform writes its part.
  const auto clip = std::make_unique_for_overwrite<glm::dvec4[]>(visible_vertices);
  size_t clip_used = 0;
  uint vertex_offset = 0;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const Mesh& mesh = meshes[m];
    const size_t shade_base = id - 1;  // the mesh's first shading record
    st.triangles_in += mesh.triangles.size();
    const uint faces = mesh.tri_faces.empty() ? uint(mesh.triangles.size()) : mesh.face_count;
    if (where[m] == BoxClass::outside) {  // skipped whole; its shading records are never read
      st.culled_box += mesh.triangles.size();
      if (!s.raster_only) {
        std::fill_n(f.shade.begin() + shade_base, mesh.triangles.size(), TriShade{});
        std::fill_n(f.tri_faces.begin() + shade_base, mesh.triangles.size(), 0u);
      }
      first_face += faces;
      id += uint(mesh.triangles.size());
      continue;
    }
    auto t1 = Clock::now();
    const glm::dmat4 model(mesh.model);
    const bool has_normals = !mesh.normals.empty();
    const glm::dmat3 normal_matrix = glm::inverse(glm::transpose(glm::dmat3(model)));
    // Kept past this pass only where read: the WC positions by the plane
    // back-face test and the edges, the normals by the edges.
    const bool vertex_facing = has_normals && !s.raster_only, edges = s.wireframe != Wireframe::off;
    world.resize(edges || !vertex_facing ? mesh.positions.size() : 0);
    world_n.resize(edges && vertex_facing ? mesh.positions.size() : 0);
    facing.resize(vertex_facing ? mesh.positions.size() : 0);
    const uint clip_base = uint(clip_used);
    clip_used += mesh.positions.size();
    const std::span<glm::dvec4> mesh_clip(clip.get() + clip_base, mesh.positions.size());
    parallel_blocks(mesh.positions.size(), [&](size_t, size_t begin, size_t end) {
      // What the loop reads but never changes, in locals: through the
      // captures it was reloaded per vertex (a store of a double might have
      // changed a matrix, as far as the compiler knew): 0.30 -> 0.24 ms.
      const glm::dmat4 to_world = model, to_clip = clip_from_world;
      const glm::dmat3 to_world_normal = normal_matrix;
      const glm::dvec4 eye = eye_npc;
      const glm::vec3* const positions = mesh.positions.data();
      const glm::vec3* const normals = has_normals ? mesh.normals.data() : nullptr;
      const glm::vec2* const uvs = mesh.uvs.empty() ? nullptr : mesh.uvs.data();
      glm::dvec3* const world_out = world.empty() ? nullptr : world.data();
      glm::dvec3* const world_n_out = world_n.empty() ? nullptr : world_n.data();
      uint8_t* const facing_out = facing.empty() ? nullptr : facing.data();
      glm::dvec4* const clip_out = mesh_clip.data();
      Vertex* const vertices = s.raster_only ? nullptr : f.vertices.data() + vertex_offset;
      for (size_t i = begin; i < end; ++i) {
        const glm::vec3 mc = positions[i];
        const glm::dvec3 w(to_world * glm::dvec4(glm::dvec3(mc), 1.0));
        if (world_out) world_out[i] = w;
        clip_out[i] = to_clip * glm::dvec4(w, 1.0);
        if (!vertices) continue;  // raster records only
        glm::dvec3 n(0.0);
        if (normals) {
          n = to_world_normal * glm::dvec3(normals[i]);
          double len = glm::length(n);
          n = len > 0 ? n / len : n;
          if (world_n_out) world_n_out[i] = n;
          facing_out[i] = backface_e(n, w, eye) >= 0;
        }
        const glm::vec2 st = uvs ? uvs[i] : glm::vec2(0.0f);
        vertices[i] = {float(w.x), float(w.y), float(w.z), float(n.x), float(n.y), float(n.z),
                       st.x, st.y, mc.x, mc.y, mc.z, 0.0f};
      }
    });
    const Shading shading = s.force_shading ? s.shading : mesh.shading.value_or(s.shading);
    const bool given = !mesh.colors.empty();  // displayed as given, unlit (radiosity)
    f.needs_corners |= !s.raster_only && !given && shading != Shading::phong;
    if (given && !s.raster_only) {
      f.given_corners.resize(shade_base);
      for (const glm::uvec3& t : mesh.triangles) {
        Corners c;
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) c.c[3 * i + k] = mesh.colors[t[i]][k];
        f.given_corners.push_back(c);
      }
    }
    if (!s.raster_only) {
      auto highlight = [&](uint m) { return f.materials[m].ks != 0.0f; };
      f.highlights |= !given && (mesh.tri_materials.empty() ? highlight(mesh.material)
                                 : std::any_of(mesh.tri_materials.begin(), mesh.tri_materials.end(), highlight));
    }
    const bool cull = s.cull == Cull::back && mesh.cull;
    if (s.wireframe != Wireframe::off)
      add_edges(mesh, world, world_n, mesh_clip, cull, eye_npc, first_face, f);
    if (!mesh.lines.empty() && !s.raster_only) add_line_primitives(mesh, mesh_clip, f);
    auto t2 = Clock::now();
    t_transform += std::chrono::duration<double, std::milli>(t2 - t1).count();

    // One pass over the triangles: each one's shading record, its verdict,
    // and for those inside the view volume their setup, block by block.
    const size_t used = parallel_blocks(mesh.triangles.size(), [&](size_t b, size_t begin, size_t end) {
      TriBlock& out = blocks[b];
      out.tris.clear(), out.to_clip.clear();
      if (solid) out.tris.reserve(end - begin);
      // What the loop reads but never changes, in locals: through the
      // captures it was reloaded for every triangle, as any store might have
      // changed it (an offset added to each index, by a store of a uint):
      // cull+setup 0.94 -> 0.80 ms with the corners passed by reference.
      const glm::uvec3* const triangles = mesh.triangles.data();
      const glm::dvec4* const corner = mesh_clip.data();
      const bool records = !s.raster_only;
      TriShade* const shade = records ? f.shade.data() + shade_base : nullptr;
      uint32_t* const face_ids = records ? f.tri_faces.data() + shade_base : nullptr;
      const uint32_t* const faces_of = mesh.tri_faces.empty() ? nullptr : mesh.tri_faces.data();
      const uint32_t* const materials_of = mesh.tri_materials.empty() ? nullptr : mesh.tri_materials.data();
      const uint mesh_material = mesh.material, face_base = first_face, id_base = id, vertex_base = vertex_offset;
      const uint clip_at = clip_base, record_shading = shading_code(given ? std::nullopt : std::optional(shading));
      const int width = s.width, height = s.height;
      const glm::dvec3* const world_at = world.data();
      const uint8_t* const faces_eye = facing.empty() ? nullptr : facing.data();
      const glm::dvec4 eye = eye_npc;
      const bool inside = where[m] == BoxClass::inside;
      auto verdict = [&](glm::uvec3 tri) {
        if (cull && is_back_face(tri, world_at, faces_eye, eye)) return kBackFace;
        if (inside) return kDirect;
        unsigned o0 = outcode(corner[tri.x]), o1 = outcode(corner[tri.y]), o2 = outcode(corner[tri.z]);
        return o0 & o1 & o2 & OUT_VIEW ? kOutside  // all three outside one plane of the view volume
               : (o0 | o1 | o2) & NEEDS_CLIP ? kClip
                                             : kDirect;
      };
      uint64_t backface = 0, outside = 0;
      for (size_t k = begin; k < end; ++k) {
        const glm::uvec3 tri = triangles[k];
        if (k + 8 < end) {  // corners fetched ahead: the bunny's triangles jump about (pass 1.25 -> 1.07 ms)
          const glm::uvec3 ahead = triangles[k + 8];
          for (int c = 0; c < 3; ++c) __builtin_prefetch(&corner[ahead[c]]);
        }
        const Verdict v = solid ? verdict(tri) : kOutside;
        if (records) {
          TriShade& r = shade[k];
          set_record(r, tri, vertex_base, materials_of ? materials_of[k] : mesh_material, record_shading);
          if (v == kDirect || v == kClip) set_planes(r, mesh_clip, tri);
          face_ids[k] = face_base + (faces_of ? faces_of[k] : uint(k));
        }
        if (!solid) continue;
        backface += v == kBackFace, outside += v == kOutside;
        if (v == kClip) out.to_clip.push_back({{clip_at + tri.x, clip_at + tri.y, clip_at + tri.z}, id_base + uint(k)});
        if (v != kDirect) continue;
        if (!setup_triangle(corner[tri.x], corner[tri.y], corner[tri.z], id_base + uint(k), width, height,
                            out.tris.emplace_back()))
          out.tris.pop_back();
      }
      out.backface = backface, out.outside = outside;
    });
    // Joined in block order; the blocks' setups copied side by side (one
    // after another they were a serial 2% of the host frame).
    std::vector<size_t> tris_at(used);
    for (size_t b = 0; b < used; ++b) {
      tris_at[b] = tris_used, tris_used += blocks[b].tris.size();
      to_clip.insert(to_clip.end(), blocks[b].to_clip.begin(), blocks[b].to_clip.end());
      st.culled_backface += blocks[b].backface, st.culled_outside += blocks[b].outside;
    }
    if (f.tris.size() < tris_used) f.tris.resize(tris_used);
    parallel_for(used, [&](size_t b) {
      std::copy(blocks[b].tris.begin(), blocks[b].tris.end(), f.tris.begin() + tris_at[b]);
    }, 1);
    first_face += faces;
    id += uint(mesh.triangles.size());
    if (!s.raster_only) vertex_offset += uint(mesh.positions.size());
    t_cull += ms_since(t2);
  }

  f.tris.resize(tris_used);
  // Clipped triangles' pieces, set up and merged into the others in id order:
  // a chunk of triangles is then one run of raster records and of jobs
  // (host/frame/bands.h).
  auto t3 = Clock::now();
  st.clipped = to_clip.size();
  std::vector<RasterTri> pieces;
  for (const Candidate& c : to_clip) {
    std::vector<glm::dvec4> poly = clip_triangle(clip[c.v[0]], clip[c.v[1]], clip[c.v[2]]);
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      ++st.pieces;
      const glm::dvec4 corners[3] = {poly[0], poly[k], poly[k + 1]};
      RasterTri rt;
      if (setup_triangle(corners, c.id, s.width, s.height, rt)) pieces.push_back(rt);
    }
  }
  if (!pieces.empty()) {
    std::vector<RasterTri> merged(f.tris.size() + pieces.size());
    std::merge(f.tris.begin(), f.tris.end(), pieces.begin(), pieces.end(), merged.begin(),
               [](const RasterTri& a, const RasterTri& b) { return a.id < b.id; });
    f.tris.swap(merged);
  }
  const double t_clip = ms_since(t3);

  // The tile path's lists, else the raster jobs: a frame on the tile path has
  // none (the renderers make them where they rasterize it after all).
  auto t4 = Clock::now();
  if (!s.raster_only && f.segs.empty()) {
    f.tiles = std::move(reuse.tiles), f.tile_tris = std::move(reuse.tile_tris);  // resized, as the records above
    tile_frame(f, kTileMeanListMax);
  }
  const double t_tiles = ms_since(t4);
  auto t5 = Clock::now();
  if (f.tiles.empty()) make_raster_jobs(f, f.jobs);
  const double t_jobs = ms_since(t5);
  if (!f.given_corners.empty()) f.given_corners.resize(f.shade.size());
  st.rasterized = f.tris.size();
  st.jobs = f.jobs.size();
  st.tiles = f.tiles.size(), st.tiles_shaded = tiles_with_triangles(f), st.tile_entries = f.tile_tris.size();
  st.tiles_preloaded = st.tiles_shaded - f.tiles_in_group[TILE_LISTED_SEVERAL];
  st.edges = f.edges.size();
  st.line_segments = f.segs.size();
  st.host = {{"transform", t_transform}, {"cull+setup", t_cull}, {"clip", t_clip}, {"jobs", t_jobs},
             {"tiles", t_tiles}};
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
    auto t6 = Clock::now();
    add_shadow_maps(meshes, s.shadows, f);
    st.host.push_back({"shadows", ms_since(t6)});
  }
  return f;
}

}  // namespace vks

#include "frame/frame_stages.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <functional>

#include "util/clock.h"
#include "frame/clip.h"
#include "frame/points.h"
#include "frame/setup.h"
#include "frame/vertex_pass.h"
#include "frame/wireframe.h"
#include "util/parallel.h"

namespace vks {
namespace {

// What becomes of one triangle: culled as a back face or outside the view
// volume, set up as it is, or clipped first.
enum Verdict : uint8_t { kBackFace, kOutside, kDirect, kClip };

// The SHADING_* code of a triangle's record; none: the corner colors are
// given (SHADING_GIVEN).
uint shading_code(std::optional<Shading> shading) {
  return !shading                       ? SHADING_GIVEN
         : *shading == Shading::flat    ? SHADING_FLAT
         : *shading == Shading::gouraud ? SHADING_GOURAUD
                                        : SHADING_PHONG;
}

// The shading record of one triangle (TriShade in shaders/shared/shade.h) but
// its barycentric planes, left zero: set_planes fills them in for the
// triangles that survive culling (half of a closed mesh's never reach a
// pixel). Written field by field in place: a record built aside and copied in
// stalls on store forwarding.
void set_record(TriShade& r, glm::uvec3 tri, uint vertex_offset, uint material, uint shading, uint vertex_od) {
  r.v0 = vertex_offset + tri.x, r.v1 = vertex_offset + tri.y, r.v2 = vertex_offset + tri.z;
  r.material = material;
  r.shading = shading;
  r.e0x = r.e0y = r.e0z = r.e1x = r.e1y = r.e1z = r.e2x = r.e2y = r.e2z = 0.0f;
  r.vertex_od = vertex_od, r.pad0 = 0;
}

void set_planes(TriShade& r, const glm::dvec4* clip, glm::uvec3 tri) {
  glm::dvec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const glm::dvec4& c = clip[tri[i]];
    v[i] = {c.x, c.y, c.w};
  }
  glm::dvec3 e[3] = {glm::cross(v[1], v[2]), glm::cross(v[2], v[0]), glm::cross(v[0], v[1])};
  // Only the ratios of the weights matter: scale them into float's comfortable
  // range by the power of two that brings the largest into [0.5, 1): exact,
  // and a multiply each instead of a divide. The power comes from the bits
  // (frexp and ldexp are library calls): largest's biased exponent b, and
  // 2^(1022 - b) built as the double of biased exponent 2045 - b.
  double largest = 0;
  for (auto& p : e) largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const uint64_t b = std::clamp<uint64_t>(std::bit_cast<uint64_t>(largest) >> 52, 1, 2044);
  const double scale = std::bit_cast<double>((2045 - b) << 52);
  for (auto& p : e) p *= scale;
  r.e0x = float(e[0].x), r.e0y = float(e[0].y), r.e0z = float(e[0].z);
  r.e1x = float(e[1].x), r.e1y = float(e[1].y), r.e1z = float(e[1].z);
  r.e2x = float(e[2].x), r.e2y = float(e[2].y), r.e2z = float(e[2].z);
}

// The box of an object's MC vertices (its corners go through the model matrix
// in classify_box).
Bounds bounds_of(const std::vector<glm::vec3>& positions) {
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

// Textbook 17.1: with vertex normals a face is a back face only if all of
// them face away (faces with mixed normals are drawn; `facing`: per vertex,
// whether its normal faces the eye); without (`facing` null), its plane decides.
bool is_back_face(glm::uvec3 tri, const glm::dvec3* world, const uint8_t* facing, const glm::dvec4& eye_npc) {
  if (!facing) return backface_e(world[tri.x], world[tri.y], world[tri.z], eye_npc) < 0;
  return !facing[tri.x] && !facing[tri.y] && !facing[tri.z];
}

}  // namespace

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

FrameView make_view(const glm::dmat4& clip_from_world, int width, int height) {
  return {clip_from_world, glm::inverse(clip_from_world) * glm::dvec4(0, 0, 1, 0), width, height};
}

FrameBuilder::FrameBuilder(const std::vector<Mesh>& meshes, const FrameView& view, bool records, Frame& frame)
    : meshes_(meshes), view_(view), records_(records), f_(frame), blocks_(max_blocks()) {}

void FrameBuilder::classify_objects() {
  const auto t0 = Clock::now();
  where_.resize(meshes_.size());
  size_t triangles = 0, points = 0, visible_vertices = 0, shaded_vertices = 0;
  for (size_t m = 0; m < meshes_.size(); ++m) {
    const Mesh& mesh = meshes_[m];
    where_[m] = classify_box(bounds_of(mesh.positions), view_.clip_from_world * glm::dmat4(mesh.model));
    triangles += mesh.triangles.size(), points += mesh.points.size();
    if (where_[m] == BoxClass::outside) continue;
    visible_vertices += mesh.positions.size();
    if (!mesh.triangles.empty()) shaded_vertices += mesh.positions.size();  // a point cloud's are never read
  }
  // The records keep their size from frame to frame (Frame reuse), so
  // resizing them writes nothing: every element is written once below.
  if (records_) {
    f_.vertices.resize(shaded_vertices), f_.shade.resize(triangles), f_.tri_faces.resize(triangles);
    f_.point_colors.resize(points);
  } else {
    f_.vertices.clear(), f_.shade.clear(), f_.tri_faces.clear();
  }
  f_.point_id_base = point_id_ = uint(1 + triangles);
  // Not zero-filled (a vector's resize would be 3% of the host frame): each
  // visible object's vertex pass writes its part.
  clip_ = std::make_unique_for_overwrite<glm::dvec4[]>(visible_vertices);
  if (records_) device_ = std::make_unique_for_overwrite<DeviceCorner[]>(visible_vertices);  // transform_vertices
  cull_ms_ += ms_since(t0);
}

void FrameBuilder::add_mesh(size_t m, const PassOptions& options) {
  const Mesh& mesh = meshes_[m];
  const size_t shade_base = id_ - 1;  // the mesh's first shading record
  const uint faces = mesh.tri_faces.empty() ? uint(mesh.triangles.size()) : mesh.face_count;
  f_.stats.triangles_in += mesh.triangles.size();
  if (where_[m] == BoxClass::outside) {  // skipped whole; its shading records are never read
    f_.stats.culled_box += mesh.triangles.size();
    if (records_) {
      std::fill_n(f_.shade.begin() + shade_base, mesh.triangles.size(), TriShade{});
      std::fill_n(f_.tri_faces.begin() + shade_base, mesh.triangles.size(), 0u);
      std::fill_n(f_.point_colors.begin() + (point_id_ - f_.point_id_base), mesh.points.size(), PointColor{});
    }
  } else {
    const auto t0 = Clock::now();
    MeshVertices v;
    transform_vertices(mesh, options, where_[m] == BoxClass::inside, v);
    const MeshPass pass{shade_base, options.force_shading ? options.shading : mesh.shading.value_or(options.shading),
                        !mesh.colors.empty(), options.cull == Cull::back && mesh.cull};
    if (records_) add_mesh_shading(mesh, pass);
    if (options.wireframe != Wireframe::off)
      add_edges(mesh, v.world, v.normals, v.clip, pass.cull, view_.eye_npc, first_face_, f_);
    if (!mesh.lines.empty() && records_) add_line_primitives(mesh, v.clip, f_);
    if (!mesh.points.empty() && records_) add_points(mesh, v.clip, point_id_, f_);
    const auto t1 = Clock::now();
    transform_ms_ += std::chrono::duration<double, std::milli>(t1 - t0).count();
    join_blocks(triangle_pass(m, v, options, pass));
    if (records_ && !mesh.triangles.empty()) vertex_offset_ += uint(mesh.positions.size());
    cull_ms_ += ms_since(t1);
  }
  first_face_ += faces;
  id_ += uint(mesh.triangles.size());
  point_id_ += uint(mesh.points.size());
}

// MC -> WC -> clip space per vertex, with the vertex records of a camera frame.
void FrameBuilder::transform_vertices(const Mesh& mesh, const PassOptions& options, bool inside, MeshVertices& out) {
  const glm::dmat4 model(mesh.model);
  const bool has_normals = !mesh.normals.empty();
  const glm::dmat3 normal_matrix = glm::inverse(glm::transpose(glm::dmat3(model)));
  // Kept past this pass only where read: the WC positions by the plane
  // back-face test and the edges, the normals by the edges.
  const bool shaded = records_ && !mesh.triangles.empty();  // vertex records: for triangles only
  const bool vertex_facing = has_normals && shaded, edges = options.wireframe != Wireframe::off;
  out.world.resize(edges || (!vertex_facing && !mesh.triangles.empty()) ? mesh.positions.size() : 0);
  out.normals.resize(edges && vertex_facing ? mesh.positions.size() : 0);
  out.facing.resize(vertex_facing ? mesh.positions.size() : 0);
  out.clip = std::span<glm::dvec4>(clip_.get() + clip_used_, mesh.positions.size());
  // A camera frame's mesh inside the view volume sets up every triangle that
  // faces the eye (half of a closed one's, three corners each): its vertices
  // are converted to device coordinates here, once for all the triangles that
  // share them (six in a closed mesh). Where a mesh crosses the volume's
  // bounds, few of its triangles may be set up (a cube shadow map's face sees
  // a sixth of the scene): setup converts their corners itself.
  const bool convert = records_ && inside && !mesh.triangles.empty() && options.wireframe != Wireframe::lines;
  if (convert) out.device = std::span<DeviceCorner>(device_.get() + clip_used_, mesh.positions.size());
  clip_used_ += mesh.positions.size();
  VertexPass pass;
  pass.to_world = model, pass.to_clip = view_.clip_from_world, pass.to_world_normal = normal_matrix;
  pass.eye = view_.eye_npc;
  pass.positions = mesh.positions.data();
  pass.normals = has_normals ? mesh.normals.data() : nullptr;
  pass.uvs = mesh.uvs.empty() ? nullptr : mesh.uvs.data();
  pass.ods = mesh.vertex_od.empty() ? nullptr : mesh.vertex_od.data();
  pass.world = out.world.empty() ? nullptr : out.world.data();
  pass.world_normals = out.normals.empty() ? nullptr : out.normals.data();
  pass.facing = out.facing.empty() ? nullptr : out.facing.data();
  pass.clip = out.clip.data();
  pass.device = out.device.data();  // null where not converted
  pass.width = view_.width, pass.height = view_.height;
  pass.vertices = shaded ? f_.vertices.data() + vertex_offset_ : nullptr;
  parallel_blocks(mesh.positions.size(), [&](size_t, size_t begin, size_t end) { run_vertex_pass(pass, begin, end); });
}

// What the mesh adds to the frame's shading: given corner colors
// (radiosity), whether flat or Gouraud corners are lit, whether some lit
// material has a highlight.
void FrameBuilder::add_mesh_shading(const Mesh& mesh, const MeshPass& pass) {
  f_.needs_corners |= !pass.given && pass.shading != Shading::phong;
  f_.vertex_od |= !pass.given && !mesh.triangles.empty() && !mesh.vertex_od.empty();
  if (pass.given) {
    f_.given_corners.resize(pass.shade_base);
    for (const glm::uvec3& t : mesh.triangles) {
      Corners c;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) c.c[3 * i + k] = mesh.colors[t[i]][k];
      f_.given_corners.push_back(c);
    }
  }
  // One scan of the triangles' materials serves both: whether they share
  // one (the frame's shared_material) and whether any has a highlight.
  const uint first = mesh.tri_materials.empty() ? mesh.material : mesh.tri_materials.front();
  const bool uniform =
      mesh.tri_materials.empty() || std::adjacent_find(mesh.tri_materials.begin(), mesh.tri_materials.end(),
                                                       std::not_equal_to<>()) == mesh.tri_materials.end();
  if (!mesh.triangles.empty() && !materials_mixed_) {
    materials_mixed_ = !uniform || (f_.shared_material != kNoMaterial && f_.shared_material != first);
    f_.shared_material = materials_mixed_ ? kNoMaterial : first;
  }
  auto highlight = [&](uint material) { return f_.materials[material].ks != 0.0f; };
  f_.highlights |=
      !pass.given &&
      (uniform ? highlight(first) : std::any_of(mesh.tri_materials.begin(), mesh.tri_materials.end(), highlight));
}

// One pass over the mesh's triangles: each one's shading record, its verdict,
// and for those inside the view volume their setup, block by block. Returns
// the number of blocks used.
size_t FrameBuilder::triangle_pass(size_t m, const MeshVertices& v, const PassOptions& options, const MeshPass& pass) {
  const Mesh& mesh = meshes_[m];
  const bool solid = options.wireframe != Wireframe::lines;  // lines alone need no faces
  const bool cull = pass.cull;
  const size_t shade_base = pass.shade_base;
  const uint clip_base = uint(v.clip.data() - clip_.get());
  return parallel_blocks(mesh.triangles.size(), [&](size_t b, size_t begin, size_t end) {
    TriangleBlock& out = blocks_[b];
    out.tris.clear(), out.to_clip.clear();
    if (solid) out.tris.reserve(end - begin);
    // What the loop reads but never changes, in locals: through the captures
    // it would be reloaded for every triangle, as any store might change it
    // (an offset added to each index, by a store of a uint).
    const glm::uvec3* const triangles = mesh.triangles.data();
    const glm::dvec4* const corner = v.clip.data();
    const DeviceCorner* const device = v.device.data();  // null where not converted
    TriShade* const shade = records_ ? f_.shade.data() + shade_base : nullptr;
    uint32_t* const face_ids = records_ ? f_.tri_faces.data() + shade_base : nullptr;
    const uint32_t* const faces_of = mesh.tri_faces.empty() ? nullptr : mesh.tri_faces.data();
    const uint32_t* const materials_of = mesh.tri_materials.empty() ? nullptr : mesh.tri_materials.data();
    const uint mesh_material = mesh.material, face_base = first_face_, id_base = id_, vertex_base = vertex_offset_;
    const uint clip_at = clip_base,
               record_shading = shading_code(pass.given ? std::nullopt : std::optional(pass.shading)),
               vertex_od = !pass.given && !mesh.vertex_od.empty();
    const int width = view_.width, height = view_.height;
    const glm::dvec3* const world_at = v.world.data();
    const uint8_t* const faces_eye = v.facing.empty() ? nullptr : v.facing.data();
    const glm::dvec4 eye = view_.eye_npc;
    const bool inside = where_[m] == BoxClass::inside;
    auto verdict = [&](glm::uvec3 tri) {
      if (cull && is_back_face(tri, world_at, faces_eye, eye)) return kBackFace;
      if (inside) return kDirect;
      unsigned o0 = outcode(corner[tri.x]), o1 = outcode(corner[tri.y]), o2 = outcode(corner[tri.z]);
      return o0 & o1 & o2 & OUT_VIEW       ? kOutside  // all three outside one plane of the view volume
             : (o0 | o1 | o2) & NEEDS_CLIP ? kClip
                                           : kDirect;
    };
    uint64_t backface = 0, outside = 0;
    for (size_t k = begin; k < end; ++k) {
      const glm::uvec3 tri = triangles[k];
      if (k + 8 < end) {  // corners fetched ahead: a scanned mesh's triangles jump about
        const glm::uvec3 ahead = triangles[k + 8];
        for (int c = 0; c < 3; ++c) __builtin_prefetch(&corner[ahead[c]]);
        if (device)
          for (int c = 0; c < 3; ++c) __builtin_prefetch(&device[ahead[c]]);
      }
      const Verdict verdict_k = solid ? verdict(tri) : kOutside;
      if (shade) {
        TriShade& r = shade[k];
        set_record(r, tri, vertex_base, materials_of ? materials_of[k] : mesh_material, record_shading, vertex_od);
        if (verdict_k == kDirect || verdict_k == kClip) set_planes(r, corner, tri);
        face_ids[k] = face_base + (faces_of ? faces_of[k] : uint(k));
      }
      if (!solid) continue;
      backface += verdict_k == kBackFace, outside += verdict_k == kOutside;
      if (verdict_k == kClip)
        out.to_clip.push_back({{clip_at + tri.x, clip_at + tri.y, clip_at + tri.z}, id_base + uint(k)});
      if (verdict_k != kDirect) continue;
      RasterTri& set_up = out.tris.emplace_back();
      if (device
              ? !setup_triangle(device[tri.x], device[tri.y], device[tri.z], id_base + uint(k), set_up)
              : !setup_triangle(corner[tri.x], corner[tri.y], corner[tri.z], id_base + uint(k), width, height, set_up))
        out.tris.pop_back();
    }
    out.backface = backface, out.outside = outside;
  });
}

// The blocks joined in block order, their setups copied side by side (one
// after another they were a serial 2% of the host frame). f.tris keeps its
// size until clip_crossing, so that growing it seldom writes.
void FrameBuilder::join_blocks(size_t used) {
  std::vector<size_t> tris_at(used);
  for (size_t b = 0; b < used; ++b) {
    tris_at[b] = tris_used_, tris_used_ += blocks_[b].tris.size();
    to_clip_.insert(to_clip_.end(), blocks_[b].to_clip.begin(), blocks_[b].to_clip.end());
    f_.stats.culled_backface += blocks_[b].backface, f_.stats.culled_outside += blocks_[b].outside;
  }
  if (f_.tris.size() < tris_used_) f_.tris.resize(tris_used_);
  parallel_for(
      used, [&](size_t b) { std::copy(blocks_[b].tris.begin(), blocks_[b].tris.end(), f_.tris.begin() + tris_at[b]); },
      1);
}

// Clipped triangles' pieces, set up and merged into the others in id order:
// a chunk of triangles is then one run of raster records and of jobs
// (frame/bands.h).
void FrameBuilder::clip_crossing() {
  f_.tris.resize(tris_used_);
  const auto t0 = Clock::now();
  f_.stats.clipped = to_clip_.size();
  std::vector<RasterTri> pieces;
  for (const ClipCandidate& c : to_clip_) {
    std::vector<glm::dvec4> poly = clip_triangle(clip_[c.v[0]], clip_[c.v[1]], clip_[c.v[2]]);
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      ++f_.stats.pieces;
      const glm::dvec4 corners[3] = {poly[0], poly[k], poly[k + 1]};
      RasterTri rt;
      if (setup_triangle(corners, c.id, view_.width, view_.height, rt)) pieces.push_back(rt);
    }
  }
  if (!pieces.empty()) {
    std::vector<RasterTri> merged(f_.tris.size() + pieces.size());
    std::merge(f_.tris.begin(), f_.tris.end(), pieces.begin(), pieces.end(), merged.begin(),
               [](const RasterTri& a, const RasterTri& b) { return a.id < b.id; });
    f_.tris.swap(merged);
  }
  clip_ms_ = ms_since(t0);
}

}  // namespace vks

#include "frame.h"

#include <chrono>

#include "clip.h"
#include "setup.h"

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

}  // namespace

double backface_e(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                  const glm::dvec4& eye_npc_in_wc) {
  glm::dvec3 n = glm::cross(b - a, c - a);
  return glm::dot(glm::dvec4(n, -glm::dot(n, a)), eye_npc_in_wc);
}

Frame build_frame(const std::vector<Mesh>& meshes, const FrameSettings& s) {
  Frame f;
  f.width = s.width, f.height = s.height;
  f.background = s.background;
  f.eye = glm::vec4(eye_homogeneous(s.camera));
  const glm::dmat4 clip_from_world =
      projection_matrix(s.camera, double(s.width) / double(s.height)) * view_matrix(s.camera);
  const glm::dvec4 eye_npc = glm::inverse(clip_from_world) * glm::dvec4(0, 0, 1, 0);
  FrameStats& st = f.stats;

  // A triangle that survived culling: its clip-space vertices and id.
  struct Candidate {
    glm::dvec4 v[3];
    uint id;
  };
  std::vector<Candidate> direct, to_clip, pieces;

  // Transform and cull, per object. Each stage is one pass so that its time
  // is measured once (and can later be spread over threads).
  double t_transform = 0, t_cull = 0;
  uint first_id = 1;
  std::vector<glm::dvec4> clip;
  for (const Mesh& mesh : meshes) {
    auto t0 = Clock::now();
    Bounds box;
    for (auto& p : mesh.positions) box.add(p);
    BoxClass where = classify_box(box, clip_from_world);
    st.triangles_in += mesh.triangles.size();
    for (auto& tri : mesh.triangles) {
      glm::dvec3 p[3] = {mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]};
      glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
      double len = glm::length(n);
      glm::dvec3 unit = len > 0 ? n / len : glm::dvec3(0);
      glm::dvec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
      f.shade.push_back({float(unit.x), float(unit.y), float(unit.z), float(centroid.x),
                         float(centroid.y), float(centroid.z)});
    }
    uint id = first_id;
    first_id += uint(mesh.triangles.size());
    if (where == BoxClass::outside) {
      st.culled_box += mesh.triangles.size();
      t_cull += ms_since(t0);
      continue;
    }
    auto t1 = Clock::now();
    t_cull += std::chrono::duration<double, std::milli>(t1 - t0).count();
    clip.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      clip[i] = clip_from_world * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0);
    auto t2 = Clock::now();
    t_transform += std::chrono::duration<double, std::milli>(t2 - t1).count();
    const bool cull = s.cull == Cull::back && mesh.cull;
    for (size_t k = 0; k < mesh.triangles.size(); ++k, ++id) {
      const glm::uvec3 tri = mesh.triangles[k];
      if (cull && backface_e(mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z],
                             eye_npc) < 0) {
        ++st.culled_backface;
        continue;
      }
      Candidate c{{clip[tri.x], clip[tri.y], clip[tri.z]}, id};
      if (where == BoxClass::inside) {
        direct.push_back(c);
        continue;
      }
      unsigned o0 = outcode(c.v[0]), o1 = outcode(c.v[1]), o2 = outcode(c.v[2]);
      if (o0 & o1 & o2 & OUT_VIEW)  // all three outside one plane of the view volume
        ++st.culled_outside;
      else
        ((o0 | o1 | o2) & NEEDS_CLIP ? to_clip : direct).push_back(c);
    }
    t_cull += ms_since(t2);
  }

  auto t3 = Clock::now();
  st.clipped = to_clip.size();
  for (const Candidate& c : to_clip) {
    std::vector<glm::dvec4> poly = clip_triangle(c.v[0], c.v[1], c.v[2]);
    for (size_t k = 1; k + 1 < poly.size(); ++k) pieces.push_back({{poly[0], poly[k], poly[k + 1]}, c.id});
  }
  st.pieces = pieces.size();
  double t_clip = ms_since(t3);

  auto t4 = Clock::now();
  for (const auto* list : {&direct, &pieces})
    for (const Candidate& c : *list) {
      RasterTri rt;
      if (setup_triangle(c.v, c.id, s.width, s.height, rt)) f.tris.push_back(rt);
    }
  for (size_t i = 0; i < f.tris.size(); ++i) make_jobs(f.tris[i], uint(i), s.width, s.height, f.jobs);
  st.rasterized = f.tris.size();
  st.jobs = f.jobs.size();
  st.host = {{"transform", t_transform}, {"cull", t_cull}, {"clip", t_clip}, {"setup", ms_since(t4)}};
  return f;
}

}  // namespace vks

#include "frame/shadows.h"

#include <algorithm>
#include <cmath>

#include "frame/camera.h"

namespace vks {
namespace {

// Any unit vector perpendicular to d, for an up vector.
glm::vec3 perpendicular(glm::vec3 d) {
  return glm::normalize(std::abs(d.y) < 0.9f ? glm::cross(d, glm::vec3(0, 1, 0)) : glm::cross(d, glm::vec3(1, 0, 0)));
}

}  // namespace

void add_shadow_maps(const std::vector<Mesh>& meshes, const ShadowSettings& s, Frame& f, bool keep) {
  auto wanted = [&](const Light& l) { return l.shadow_maps != 0 && s.enabled && l.type != LIGHT_AMBIENT; };
  if (std::none_of(f.lights.begin(), f.lights.end(), wanted)) {  // the scene's box is not needed
    for (Light& l : f.lights) l.shadow_map = 0, l.shadow_maps = 0;
    return;
  }
  const Bounds b = world_bounds(meshes);
  if (b.empty()) return;
  const glm::vec3 center = (b.lo + b.hi) * 0.5f;
  const float radius = std::max(glm::length(b.hi - b.lo) * 0.5f, 1e-6f);
  // All maps share one storage buffer of 8-byte texels: a point light's faces
  // get half the resolution, and all are halved until the buffer fits.
  auto side = [&](const Light& l, int shift) {
    return std::max(16, (s.resolution >> shift) >> (l.type == LIGHT_POINT));
  };
  int shift = 0;
  for (;; ++shift) {
    uint64_t bytes = 0;
    for (const Light& l : f.lights)
      if (wanted(l)) bytes += uint64_t(l.type == LIGHT_POINT ? 6 : 1) * uint64_t(side(l, shift)) * side(l, shift) * 8;
    if (bytes <= kShadowBufferBytes || (s.resolution >> shift) <= 16) break;
  }
  f.shadow_maps_kept = keep;
  uint32_t offset = 0;
  for (Light& l : f.lights) {
    const bool casts = wanted(l);
    const int size = side(l, shift);
    l.shadow_map = 0, l.shadow_maps = 0;
    if (!casts) continue;
    const glm::vec3 pos(l.px, l.py, l.pz), dir(l.dx, l.dy, l.dz);
    std::vector<Camera> views;
    ShadowMap map{};
    map.size = uint(size), map.pcf = uint(s.pcf);
    map.bias_constant = s.bias_constant, map.bias_slope = s.bias_slope;
    if (l.type == LIGHT_DIRECTIONAL) {  // orthographic, fitted to the scene's bounding sphere
      Camera c;
      c.projection = Projection::parallel;
      c.eye = center - dir * (2 * radius), c.target = center, c.up = perpendicular(dir);
      c.window = {2 * radius, 2 * radius}, c.near = radius * 0.9f, c.far = radius * 3.1f;
      views.push_back(c);
      map.kind = SHADOW_ORTHO;
      map.texel = 2 * radius / float(size);
    } else {
      // Perspective: near and far around the scene as seen from the light.
      float far = glm::length(pos - center) + radius * 1.01f;
      float near = std::max(far * 1e-4f, glm::length(pos - center) - radius * 1.01f);
      float fovy;
      std::vector<std::pair<glm::vec3, glm::vec3>> axes;  // direction, up
      if (l.type == LIGHT_SPOT) {
        fovy = std::min(2.0f * glm::degrees(std::acos(l.cos_spread)) + 5.0f, 170.0f);
        axes = {{dir, perpendicular(dir)}};
      } else {
        // Six faces, each a little wider than 90 degrees so that the filter's
        // texels around a point stay inside the face that sees it.
        fovy = 2.0f * glm::degrees(std::atan(1.0f + 2.0f * float(2 * s.pcf + 2) / float(size)));
        axes = {{{1, 0, 0}, {0, 1, 0}},  {{-1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, -1}},
                {{0, -1, 0}, {0, 0, 1}}, {{0, 0, 1}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}}};
      }
      for (auto [d, up] : axes) {
        Camera c;
        c.eye = pos, c.target = pos + d, c.up = up, c.fovy = fovy, c.near = near, c.far = far;
        views.push_back(c);
      }
      map.kind = SHADOW_PERSPECTIVE;
      map.texel = 2.0f * std::tan(glm::radians(fovy) * 0.5f) / float(size);
    }
    l.shadow_map = uint(f.shadow_maps.size()) + 1;
    l.shadow_maps = uint(views.size());
    for (const Camera& c : views) {
      DepthView view;
      view.width = view.height = size;
      view.cull = Cull::none;  // both sides cast shadows; the bias keeps surfaces from shadowing themselves
      view.tiles = true;
      view.clip_from_world = projection_matrix(c, 1.0) * view_matrix(c);
      map.clip_from_world = glm::mat4(view.clip_from_world);
      map.near = c.near, map.far = c.far;
      map.offset = offset;
      offset += uint32_t(size) * uint32_t(size);
      f.shadow_maps.push_back(map);
      if (!keep) f.shadow_frames.push_back(build_depth_frame(meshes, view));
    }
  }
}

}  // namespace vks

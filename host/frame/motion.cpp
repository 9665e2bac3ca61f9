#include "frame/motion.h"

#include <stdexcept>

#include "frame/frame.h"
#include "util/parallel.h"

namespace vks {
namespace {

// Where world point p lands in a w x h image through `clip_from_world`, in
// pixels with pixel (i, j)'s centre at (i + 0.5, j + 0.5); false behind it.
bool project(const glm::dmat4& clip_from_world, const glm::dvec3& p, int w, int h, glm::dvec2& at) {
  const glm::dvec4 c = clip_from_world * glm::dvec4(p, 1.0);
  if (!(c.w > 0)) return false;
  at = {(c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h};
  return true;
}

}  // namespace

std::vector<glm::vec2> motion_vectors(const std::vector<Mesh>& meshes, std::span<const uint32_t> ids,
                                      const MotionFrames& m) {
  if (!m.previous_models.empty() && m.previous_models.size() != meshes.size())
    throw std::invalid_argument("previous transforms: one per object");
  const int w = m.width, h = m.height;
  const std::vector<uint32_t> first = object_first_ids(meshes);
  const glm::dmat4 world_from_clip = glm::inverse(m.clip_from_world);
  std::vector<glm::dmat4> models(meshes.size());
  for (size_t i = 0; i < meshes.size(); ++i) models[i] = glm::dmat4(meshes[i].model);
  std::vector<glm::dmat4> back(meshes.size(), glm::dmat4(1.0));  // this frame's world to the previous frame's
  std::vector<char> still(meshes.size(), m.previous_clip_from_world == m.clip_from_world);  // exactly 0, no rounding
  for (size_t i = 0; i < meshes.size() && !m.previous_models.empty(); ++i)
    if (m.previous_models[i] != models[i]) {
      back[i] = m.previous_models[i] * glm::inverse(models[i]);
      still[i] = false;
    }
  std::vector<glm::vec2> out(size_t(w) * size_t(h), glm::vec2(0.0f));
  parallel_for(out.size(), [&](size_t q) {
    const uint32_t id = ids[q];
    const uint32_t object = object_of(first, id);
    if (object == 0 || still[object - 1]) return;
    const Mesh& mesh = meshes[object - 1];
    const glm::uvec3 t = mesh.triangles[id - first[object - 1]];
    const glm::dmat4& model = models[object - 1];
    const glm::dvec3 a(model * glm::dvec4(glm::dvec3(mesh.positions[t.x]), 1.0)),
        b(model * glm::dvec4(glm::dvec3(mesh.positions[t.y]), 1.0)),
        c(model * glm::dvec4(glm::dvec3(mesh.positions[t.z]), 1.0));
    // The pixel centre's ray: two points of it, at two depths.
    const glm::dvec2 centre(double(q % size_t(w)) + 0.5, double(q / size_t(w)) + 0.5);
    const glm::dvec2 ndc(2.0 * centre.x / w - 1.0, 1.0 - 2.0 * centre.y / h);
    const glm::dvec4 p0 = world_from_clip * glm::dvec4(ndc, 0.25, 1.0),
                     p1 = world_from_clip * glm::dvec4(ndc, 0.75, 1.0);
    const glm::dvec3 r0 = glm::dvec3(p0) / p0.w, r1 = glm::dvec3(p1) / p1.w;
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double along = glm::dot(n, r1 - r0);
    if (along == 0) return;
    const glm::dvec3 p = r0 + (r1 - r0) * (glm::dot(n, a - r0) / along);
    glm::dvec2 before;
    if (!project(m.previous_clip_from_world, glm::dvec3(back[object - 1] * glm::dvec4(p, 1.0)), w, h, before)) return;
    out[q] = glm::vec2(before - centre);
  });
  return out;
}

}  // namespace vks

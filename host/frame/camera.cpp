#include "frame/camera.h"

#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

namespace vks {
namespace {
bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

void validate(const Camera& c) {
  if (!finite(c.eye) || !finite(c.target) || !finite(c.up))
    throw std::invalid_argument("--eye/--target/--up: coordinates must be finite numbers");
  glm::vec3 view = c.target - c.eye;
  if (glm::length(view) == 0.0f) throw std::invalid_argument("--eye and --target must differ");
  if (glm::length(glm::cross(view, c.up)) <= 1e-6f * glm::length(view) * glm::length(c.up))
    throw std::invalid_argument("--up must not be parallel to the viewing direction");
  if (!std::isfinite(c.near) || !std::isfinite(c.far))
    throw std::invalid_argument("--near/--far must be finite numbers");
  if (c.projection == Projection::perspective) {
    if (!(c.fovy > 0.0f && c.fovy < 180.0f))
      throw std::invalid_argument("--fovy " + std::to_string(c.fovy) + ": must lie in (0, 180)");
    if (!(c.near > 0.0f)) throw std::invalid_argument("--near must be > 0 for a perspective camera");
  } else if (!(c.window.x > 0.0f && c.window.y > 0.0f && std::isfinite(c.window.x) && std::isfinite(c.window.y))) {
    throw std::invalid_argument("--window: width and height must be > 0");
  }
  if (!(c.near < c.far)) throw std::invalid_argument("--near must be less than --far");
}

glm::dmat4 view_matrix(const Camera& c) {
  return glm::lookAt(glm::dvec3(c.eye), glm::dvec3(c.target), glm::dvec3(c.up));
}

glm::dmat4 projection_matrix(const Camera& c, double aspect) {
  double n = c.near, f = c.far;
  glm::dmat4 p(0.0);  // column-major: p[col][row]
  if (c.projection == Projection::perspective) {
    double t = 1.0 / std::tan(glm::radians(double(c.fovy)) * 0.5);
    p[0][0] = t / aspect;
    p[1][1] = t;
    if (c.lens) p[0][0] = c.lens->x, p[1][1] = c.lens->y, p[2][0] = c.lens->z, p[2][1] = c.lens->w;
    // z_clip = n/(f-n) z_v + nf/(f-n), w_clip = -z_v = d  =>  z/w = n(f-d)/(d(f-n)).
    p[2][2] = n / (f - n);
    p[3][2] = n * f / (f - n);
    p[2][3] = -1.0;
  } else {
    p[0][0] = 2.0 / c.window.x;
    p[1][1] = 2.0 / c.window.y;
    p[2][2] = 1.0 / (f - n);  // z = (f + z_v)/(f - n) = (f - d)/(f - n)
    p[3][2] = f / (f - n);
    p[3][3] = 1.0;
  }
  return p;
}

double view_distance(const Camera& c, double depth) {
  const double n = c.near, f = c.far;
  if (c.projection == Projection::parallel) return f - depth * (f - n);
  return n * f / (depth * (f - n) + n);
}

glm::dvec4 eye_homogeneous(const Camera& c) {
  if (c.projection == Projection::perspective) return glm::dvec4(glm::dvec3(c.eye), 1.0);
  return glm::dvec4(glm::normalize(glm::dvec3(c.eye) - glm::dvec3(c.target)), 0.0);
}

Bounds world_bounds(const Mesh& m) {
  Bounds b;
  for (const glm::vec3& p : m.positions) b.add(glm::vec3(m.model * glm::vec4(p, 1.0f)));
  return b;
}

Bounds world_bounds(const std::vector<Mesh>& meshes) {
  Bounds b;
  for (const Mesh& m : meshes) b.add(world_bounds(m));
  return b;
}

Camera frame_bounds(const Bounds& b, double aspect, float fovy) {
  Camera c;
  c.fovy = fovy;
  glm::dvec3 center = (glm::dvec3(b.lo) + glm::dvec3(b.hi)) * 0.5;
  double radius = std::max(glm::length(glm::dvec3(b.hi) - glm::dvec3(b.lo)) * 0.5, 1e-6);
  double half = glm::radians(double(fovy)) * 0.5;
  double half_x = std::atan(std::tan(half) * aspect);
  double dist = radius / std::sin(std::min(half, half_x)) * 1.05;
  glm::dvec3 dir = glm::normalize(glm::dvec3(0.0, 0.25, 1.0));
  c.target = glm::vec3(center);
  c.eye = glm::vec3(center + dir * dist);
  c.up = glm::vec3(0, 1, 0);
  c.near = float(std::max(dist - radius * 1.1, dist * 1e-3));
  c.far = float(dist + radius * 1.1);
  return c;
}

}  // namespace vks

#include "radiosity/hemicube.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "util/clock.h"
#include "shaders/shared/hemicube.h"
#include "reference/cpu_reference.h"
#include "vk/gpu.h"

namespace vks {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Integral of 1 / (1 + x^2 + y^2)^2 over [0, a] x [0, b] (odd in a and in b).
double top_integral(double a, double b) {
  double sa = std::sqrt(1 + a * a), sb = std::sqrt(1 + b * b);
  return 0.5 * (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb));
}

// Integral of z / (1 + y^2 + z^2)^2 over [y0, y1] x [z0, z1]: the z integral
// is [-1 / (2 (1 + y^2 + z^2))], the y integral of 1 / (c^2 + y^2) is atan(y / c) / c.
double side_integral(double y0, double y1, double z0, double z1) {
  auto a = [&](double z) {
    double c = std::sqrt(1 + z * z);
    return (std::atan(y1 / c) - std::atan(y0 / c)) / c;
  };
  return 0.5 * (a(z0) - a(z1));
}

// An off-centre perspective looking down -z, window [l, r] x [b, t] at distance 1,
// reversed depth (near 1, far 0) like the camera's.
glm::dmat4 frustum(double l, double r, double b, double t, double n, double f) {
  glm::dmat4 p(0.0);
  p[0][0] = 2 / (r - l);
  p[2][0] = (r + l) / (r - l);
  p[1][1] = 2 / (t - b);
  p[2][1] = (t + b) / (t - b);
  p[2][2] = n / (f - n);
  p[3][2] = n * f / (f - n);
  p[2][3] = -1;
  return p;
}

}  // namespace

HemicubeWeights hemicube_weights(int n) {
  if (n < 8 || n > 4096 || n % 2)
    throw std::invalid_argument("--hemicube " + std::to_string(n) + ": must be even and in [8, 4096]");
  HemicubeWeights w;
  w.n = n;
  const double cell = 2.0 / n;
  for (int row = 0; row < n; ++row)  // top face: row 0 at y = +1
    for (int col = 0; col < n; ++col) {
      double x0 = -1 + col * cell, x1 = x0 + cell, y1 = 1 - row * cell, y0 = y1 - cell;
      double v = top_integral(x1, y1) - top_integral(x0, y1) - top_integral(x1, y0) + top_integral(x0, y0);
      w.top.push_back(v / kPi);
    }
  for (int row = 0; row < n / 2; ++row)  // a side face: row 0 at z = 1, the last row at the base
    for (int col = 0; col < n; ++col) {
      double y0 = -1 + col * cell, z1 = 1 - row * cell;
      w.side.push_back(side_integral(y0, y0 + cell, z1 - cell, z1) / kPi);
    }
  for (double v : w.top) w.fixed.push_back(uint64_t(std::llround(v * HEMICUBE_UNIT_SCALE)));
  for (double v : w.side) w.fixed.push_back(uint64_t(std::llround(v * HEMICUBE_UNIT_SCALE)));
  return w;
}

std::vector<glm::dmat4> hemicube_faces(const glm::dvec3& p, const glm::dvec3& normal, double near, double far,
                                       double spin) {
  const glm::dvec3 n = glm::normalize(normal);
  const glm::dvec3 u0 =
      glm::normalize(std::abs(n.x) < 0.6 ? glm::cross(n, glm::dvec3(1, 0, 0)) : glm::cross(n, glm::dvec3(0, 1, 0)));
  const glm::dvec3 u = std::cos(spin) * u0 + std::sin(spin) * glm::cross(n, u0);
  const glm::dvec3 v = glm::cross(n, u);
  auto look = [&](glm::dvec3 forward, glm::dvec3 up) {
    // View space: -z forward, +y up, +x = forward x up.
    glm::dvec3 x = glm::cross(forward, up), y = up, z = -forward;
    glm::dmat4 m(1.0);
    for (int i = 0; i < 3; ++i) m[i][0] = x[i], m[i][1] = y[i], m[i][2] = z[i];
    m[3] = glm::dvec4(-glm::dot(x, p), -glm::dot(y, p), -glm::dot(z, p), 1);
    return m;
  };
  const glm::dmat4 top = frustum(-1, 1, -1, 1, near, far), side = frustum(-1, 1, 0, 1, near, far);
  return {top * look(n, v), side * look(u, n), side * look(-u, n), side * look(v, n), side * look(-v, n)};
}

namespace {

// The item-buffer frames of the five faces' projections.
std::vector<Frame> face_frames(const HemicubeScene& scene, const std::vector<glm::dmat4>& faces, int n, Cull cull) {
  std::vector<Frame> frames;
  for (size_t k = 0; k < faces.size(); ++k)
    frames.push_back(build_depth_frame({scene.mesh}, {n, k == 0 ? n : n / 2, faces[k], cull}));
  return frames;
}

}  // namespace

std::vector<Frame> hemicube_frames(const HemicubeScene& scene, const glm::dvec3& p, const glm::dvec3& normal, int n,
                                   double spin, Cull cull) {
  return face_frames(scene, hemicube_faces(p, normal, scene.near, scene.far, spin), n, cull);
}

namespace {

// The five faces rasterized by the GPU or the CPU reference: the row of
// `weights` (none: no row) and, with `items`, the z-buffers.
std::vector<uint64_t> render_hemicube(const HemicubeScene& scene, const std::vector<Frame>& frames,
                                      const std::vector<uint64_t>& weights, GpuRenderer* gpu,
                                      std::vector<std::vector<uint64_t>>* items, HemicubeTimes* times) {
  const auto t0 = Clock::now();
  std::vector<uint64_t> row;
  if (gpu) {
    GpuRenderer::HemicubeGpuTimes gpu_times;
    row = gpu->hemicube(frames, scene.tri_patch, weights, scene.patches, items, times ? &gpu_times : nullptr);
    if (times)
      times->raster_ms += gpu_times.raster_ms, times->sum_ms += gpu_times.sum_ms, times->gpu_call_ms += ms_since(t0);
    return row;
  }
  if (!weights.empty()) row.assign(scene.patches, 0);
  const size_t side_offset = size_t(frames[0].width) * size_t(frames[0].height);
  for (size_t k = 0; k < frames.size(); ++k) {
    std::vector<uint64_t> zbuf = rasterize(frames[k]);
    const size_t offset = k == 0 ? 0 : side_offset;
    for (size_t c = 0; c < zbuf.size() && !weights.empty(); ++c)
      if (uint id = key_id(zbuf[c])) row[scene.tri_patch[id - 1]] += weights[offset + c];
    if (items) items->push_back(std::move(zbuf));
  }
  if (times) times->raster_ms += ms_since(t0);
  return row;
}

}  // namespace

std::vector<uint64_t> hemicube_row(const HemicubeScene& scene, const HemicubeWeights& w, const glm::dvec3& p,
                                   const glm::dvec3& normal, GpuRenderer* gpu, double spin, HemicubeTimes* times) {
  const auto t0 = Clock::now();
  std::vector<Frame> frames = hemicube_frames(scene, p, normal, w.n, spin);
  if (times) times->setup_ms += ms_since(t0), ++times->hemicubes;
  return render_hemicube(scene, frames, w.fixed, gpu, nullptr, times);
}

HemicubeView hemicube_view(const HemicubeScene& scene, int n, const glm::dvec3& p, const glm::dvec3& normal,
                           GpuRenderer* gpu, double spin, HemicubeTimes* times) {
  const auto t0 = Clock::now();
  HemicubeView view;
  view.p = p, view.n = n;
  view.faces = hemicube_faces(p, normal, scene.near, scene.far, spin);
  std::vector<Frame> frames = face_frames(scene, view.faces, n, Cull::none);
  if (times) times->setup_ms += ms_since(t0), ++times->hemicubes;
  render_hemicube(scene, frames, {}, gpu, &view.items, times);
  return view;
}

}  // namespace vks

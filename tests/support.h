// Shared test helpers: the validated GPU, meshes with known structure, and
// frames built the way `vkscan render` builds them.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "frame/frame.h"
#include "scene/mesh.h"
#include "vk/gpu.h"

namespace vks::test {

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// One validated GPU for the whole test binary; null (with the reason) if none.
struct SharedGpu {
  std::unique_ptr<Gpu> gpu;
  std::string error;
};
inline SharedGpu& shared_gpu() {
  static SharedGpu s = [] {
    SharedGpu r;
    try {
      r.gpu = std::make_unique<Gpu>(GpuOptions{-1, true});
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    return r;
  }();
  return s;
}

// Fixture for tests on the GPU path: skips without a device (fails with CI=true),
// and fails on any validation message the test produced.
class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SharedGpu& s = shared_gpu();
    if (!s.gpu) {
      if (in_ci()) FAIL() << "CI=true and no usable Vulkan device: " << s.error;
      GTEST_SKIP() << "no usable Vulkan device: " << s.error;
    }
    gpu = s.gpu.get();
    messages_before = gpu->validation_messages();
  }
  void TearDown() override {
    if (gpu) {
      EXPECT_EQ(gpu->validation_messages(), messages_before) << "validation messages";
    }
  }
  Gpu* gpu = nullptr;
  uint64_t messages_before = 0;
};

inline Mesh single(std::vector<glm::vec3> positions, bool cull = true) {
  Mesh m;
  m.positions = std::move(positions);
  for (unsigned i = 0; i + 2 < m.positions.size(); i += 3) m.triangles.push_back({i, i + 1, i + 2});
  m.cull = cull;
  return m;
}

// n x n quads in the z = 0 plane over [-s, s]^2, two triangles each, shared vertices.
inline Mesh grid(int n, float s) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({-s + 2 * s * i / n, -s + 2 * s * j / n, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

// A regular k-gon of radius r in the z = 0 plane, fanned from vertex 0.
inline Mesh polygon_fan(int k, float r) {
  Mesh m;
  std::vector<unsigned> poly;
  for (int i = 0; i < k; ++i) {
    float a = 6.2831853f * i / k + 0.1f;
    m.positions.push_back({r * std::cos(a), r * std::sin(a), 0});
    poly.push_back(i);
  }
  add_polygon(m, poly);
  return m;
}

// A closed UV sphere (outward, counter-clockwise faces) with pole vertices.
inline Mesh sphere(int rings, int segments, float r, glm::vec3 c = {0, 0, 0}) {
  Mesh m;
  m.positions.push_back(c + glm::vec3(0, r, 0));
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      float th = 3.14159265f * j / rings, ph = 6.2831853f * i / segments;
      m.positions.push_back(c + r * glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph)));
    }
  unsigned south = unsigned(m.positions.size());
  m.positions.push_back(c + glm::vec3(0, -r, 0));
  auto at = [&](int j, int i) { return unsigned(1 + (j - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) m.triangles.push_back({0, at(1, i), at(1, i + 1)});
  for (int j = 1; j + 1 < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({at(j, i), at(j + 1, i), at(j + 1, i + 1)});
      m.triangles.push_back({at(j, i), at(j + 1, i + 1), at(j, i + 1)});
    }
  for (int i = 0; i < segments; ++i) m.triangles.push_back({south, at(rings - 1, i + 1), at(rings - 1, i)});
  return m;
}

// A random triangle soup inside the cube [-s, s]^3 (intersections allowed).
inline Mesh soup(int count, float s, unsigned seed, float size = 0.5f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-s, s), d(-size, size);
  std::vector<glm::vec3> p;
  for (int i = 0; i < count; ++i) {
    glm::vec3 c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) p.push_back(c + glm::vec3(d(rng), d(rng), d(rng)));
  }
  return single(p);
}

inline FrameSettings settings(int w, int h, glm::vec3 eye, glm::vec3 target = {0, 0, 0}, Cull cull = Cull::back) {
  FrameSettings s;
  s.width = w, s.height = h;
  s.camera.eye = eye, s.camera.target = target;
  s.camera.near = 0.5f, s.camera.far = 20.0f;
  s.cull = cull;
  // One light of each type, so that colors exercise the whole reflection model.
  s.lights = {Light{LIGHT_AMBIENT, 0.1f, 0.1f, 0.1f},
              Light{LIGHT_DIRECTIONAL, 0.5f, 0.5f, 0.5f, 0, 0, 0, -0.48f, -0.6f, -0.64f, 1, 0},
              Light{LIGHT_POINT, 1.0f, 0.8f, 0.6f, 1, 2, 3, 0, 0, 0, 1, 0.2f},
              Light{LIGHT_SPOT, 0.8f, 0.8f, 1.0f, 0, 3, 1, 0, -0.949f, -0.316f, 1, 0, 0.8f, 4}};
  return s;
}

// Clip-space vertices of every triangle in scene order, for the peer rasterizer.
inline std::vector<glm::vec4> peer_vertices(const std::vector<Mesh>& meshes, const FrameSettings& s) {
  glm::dmat4 m = projection_matrix(s.camera, double(s.width) / s.height) * view_matrix(s.camera);
  std::vector<glm::vec4> out;
  for (auto& mesh : meshes)
    for (auto& t : mesh.triangles)
      for (unsigned i : {t.x, t.y, t.z}) out.push_back(glm::vec4(m * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0)));
  return out;
}

}  // namespace vks::test

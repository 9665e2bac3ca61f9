// The vertex pass computes two vertices at a time in vectors of doubles
// (frame/vertex_pass.cpp). The kernels and the CPU reference read the same
// records, so a rounding of its own would pass every image test; here each
// output is held bit for bit to glm's products vertex by vertex, as the host
// computed them before: WC and clip positions, unit normals, the back-face
// test, the device coordinates setup reads and the shading's vertex records.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/frame.h"
#include "frame/setup.h"
#include "frame/vertex_pass.h"

namespace vks {
namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

TEST(VertexPass, PairsEqualGlmVertexByVertex) {
  constexpr size_t n = 1001;  // odd: a block ends with a vertex on its own
  constexpr int width = 640, height = 360;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<glm::vec3> positions(n), normals(n), ods(n);
  std::vector<glm::vec2> uvs(n);
  for (size_t i = 0; i < n; ++i) {
    positions[i] = {u(rng), u(rng), u(rng)};
    normals[i] = i % 97 == 0 ? glm::vec3(0.0f) : glm::vec3(u(rng), u(rng), u(rng));  // some of zero length
    uvs[i] = {u(rng), u(rng)}, ods[i] = {u(rng), u(rng), u(rng)};
  }
  glm::dmat4 model = glm::translate(glm::dmat4(1.0), glm::dvec3(0.3, -0.2, 0.1));
  model = glm::rotate(model, 0.7, glm::dvec3(0.2, 1.0, 0.4)) * glm::scale(glm::dmat4(1.0), glm::dvec3(1.5, 0.8, 1.1));
  const glm::dmat4 clip_from_world = glm::perspective(0.9, double(width) / height, 0.5, 20.0) *
                                     glm::lookAt(glm::dvec3(1.0, 2.0, 4.0), glm::dvec3(0.0), glm::dvec3(0, 1, 0));

  std::vector<glm::dvec3> world(n), world_normals(n);
  std::vector<uint8_t> facing(n);
  std::vector<glm::dvec4> clip(n);
  std::vector<DeviceCorner> device(n);
  std::vector<Vertex> vertices(n);
  VertexPass pass;
  pass.to_world = model, pass.to_clip = clip_from_world;
  pass.to_world_normal = glm::inverse(glm::transpose(glm::dmat3(model)));
  pass.eye = glm::inverse(clip_from_world) * glm::dvec4(0, 0, 1, 0);
  pass.positions = positions.data(), pass.normals = normals.data(), pass.uvs = uvs.data(), pass.ods = ods.data();
  pass.world = world.data(), pass.world_normals = world_normals.data(), pass.facing = facing.data();
  pass.clip = clip.data(), pass.device = device.data(), pass.width = width, pass.height = height;
  pass.vertices = vertices.data();
  run_vertex_pass(pass, 0, 500);  // blocks of even and odd starts and lengths
  run_vertex_pass(pass, 500, 777);
  run_vertex_pass(pass, 777, n);

  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 w(model * glm::dvec4(glm::dvec3(positions[i]), 1.0));
    const glm::dvec4 c = clip_from_world * glm::dvec4(w, 1.0);
    glm::dvec3 nw = pass.to_world_normal * glm::dvec3(normals[i]);
    const double len = glm::length(nw);
    nw = len > 0 ? nw / len : nw;
    ASSERT_TRUE(same_bits(world[i], w)) << "vertex " << i;
    ASSERT_TRUE(same_bits(clip[i], c)) << "vertex " << i;
    ASSERT_TRUE(same_bits(world_normals[i], nw)) << "vertex " << i;
    ASSERT_EQ(facing[i], backface_e(nw, w, pass.eye) >= 0) << "vertex " << i;
    const DeviceCorner d = device_corner(c, width, height);
    ASSERT_EQ(device[i].x, d.x) << "vertex " << i;
    ASSERT_EQ(device[i].y, d.y) << "vertex " << i;
    ASSERT_TRUE(same_bits(device[i].z, d.z)) << "vertex " << i;
    const Vertex v = {
        float(w.x),     float(w.y),     float(w.z),     float(nw.x), float(nw.y), float(nw.z), uvs[i].x, uvs[i].y,
        positions[i].x, positions[i].y, positions[i].z, ods[i].x,    ods[i].y,    ods[i].z,    0.0f,     0.0f};
    ASSERT_TRUE(same_bits(vertices[i], v)) << "vertex " << i;
  }

  // A mesh without normals: its records' normals are zero, no facing test.
  pass.normals = nullptr, pass.world_normals = nullptr, pass.facing = nullptr;
  run_vertex_pass(pass, 1, n);
  for (size_t i = 1; i < n; ++i) {
    ASSERT_TRUE(same_bits(clip[i], clip_from_world * glm::dvec4(world[i], 1.0))) << "vertex " << i;
    ASSERT_TRUE(vertices[i].nx == 0.0f && vertices[i].ny == 0.0f && vertices[i].nz == 0.0f) << "vertex " << i;
    ASSERT_EQ(vertices[i].px, float(world[i].x)) << "vertex " << i;
  }
}

}  // namespace
}  // namespace vks

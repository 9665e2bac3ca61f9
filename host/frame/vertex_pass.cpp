#include "frame/vertex_pass.h"

#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "frame/frame.h"

namespace vks {
namespace {

// Two vertices at a time, lane k holding vertex i + k: each lane runs one
// vertex's operations in glm's order (see transform_one), so its bits are
// the same, and each instruction does the work of two (SSE2's two doubles):
// the vertex pass 20% faster than one vertex at a time.
using Double2 = double __attribute__((vector_size(2 * sizeof(double))));
using Float2 = float __attribute__((vector_size(2 * sizeof(float))));
using Float4 = float __attribute__((vector_size(4 * sizeof(float))));
using Int2 = int64_t __attribute__((vector_size(2 * sizeof(int64_t))));

// Component c of the vertices i and i + 1.
[[gnu::always_inline]] inline Double2 lanes(const glm::vec3* v, size_t i, int c) {
  return Double2{v[i][c], v[i + 1][c]};
}

// Row r of glm's m * vec4(x, y, z, 1): (m0 x + m1 y) + (m2 z + m3 * 1).
[[gnu::always_inline]] inline Double2 affine_row(const glm::dmat4& m, int r, Double2 x, Double2 y, Double2 z) {
  return (m[0][r] * x + m[1][r] * y) + (m[2][r] * z + m[3][r]);
}

// Row r of glm's m * vec3(x, y, z): (m0 x + m1 y) + m2 z.
[[gnu::always_inline]] inline Double2 linear_row(const glm::dmat3& m, int r, Double2 x, Double2 y, Double2 z) {
  return (m[0][r] * x + m[1][r] * y) + m[2][r] * z;
}

// The shading's record of vertex i, its WC position and normal w and n.
[[gnu::always_inline]] inline void write_vertex(const VertexPass& p, size_t i, glm::vec3 w, glm::vec3 n) {
  const glm::vec3 mc = p.positions[i];
  const glm::vec2 uv = p.uvs ? p.uvs[i] : glm::vec2(0.0f);
  const glm::vec3 od = p.ods ? p.ods[i] : glm::vec3(0.0f);
  p.vertices[i] = {w.x, w.y, w.z, n.x, n.y, n.z, uv.x, uv.y, mc.x, mc.y, mc.z, od.x, od.y, od.z, 0.0f, 0.0f};
}

// One vertex (the last of an odd block).
void transform_one(const VertexPass& p, size_t i) {
  const glm::vec3 mc = p.positions[i];
  const glm::dvec3 w(p.to_world * glm::dvec4(glm::dvec3(mc), 1.0));
  if (p.world) p.world[i] = w;
  p.clip[i] = p.to_clip * glm::dvec4(w, 1.0);
  if (p.device) p.device[i] = device_corner(p.clip[i], p.width, p.height);
  if (!p.vertices) return;  // raster records only
  glm::dvec3 n(0.0);
  if (p.normals) {
    n = p.to_world_normal * glm::dvec3(p.normals[i]);
    const double len = glm::length(n);
    n = len > 0 ? n / len : n;
    if (p.world_normals) p.world_normals[i] = n;
    p.facing[i] = backface_e(n, w, p.eye) >= 0;
  }
  write_vertex(p, i, glm::vec3(w), glm::vec3(n));
}

// The unit WC normals of vertices i and i + 1, and whether each faces the
// eye (backface_e's products, in its order).
[[gnu::always_inline]] inline void normals_of_pair(const VertexPass& p, size_t i, const Double2 w[3], Double2 n[3]) {
  const Double2 ax = lanes(p.normals, i, 0), ay = lanes(p.normals, i, 1), az = lanes(p.normals, i, 2);
  for (int r = 0; r < 3; ++r) n[r] = linear_row(p.to_world_normal, r, ax, ay, az);
  const Double2 len2 = (n[0] * n[0] + n[1] * n[1]) + n[2] * n[2];
#ifdef __SSE2__
  const Double2 len = _mm_sqrt_pd(len2);  // correctly rounded, as std::sqrt: two at once
#else
  Double2 len;
  for (int k = 0; k < 2; ++k) len[k] = std::sqrt(len2[k]);
#endif
  for (int r = 0; r < 3; ++r) n[r] = len > 0 ? n[r] / len : n[r];
  const Double2 d = (n[0] * w[0] + n[1] * w[1]) + n[2] * w[2];
  const Double2 e = (n[0] * p.eye.x + n[1] * p.eye.y) + (n[2] * p.eye.z + -d * p.eye.w);
  for (int k = 0; k < 2; ++k) {
    if (p.world_normals) p.world_normals[i + k] = {n[0][k], n[1][k], n[2][k]};
    p.facing[i + k] = e[k] >= 0;
  }
}

// round_to_int (setup.h) of both lanes: where |v| < 2^51 the low word of
// v + 1.5 * 2^52 is the rounded integer, as round_to_int's conversion keeps it.
[[gnu::always_inline]] inline void round_pair(Double2 v, int out[2]) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  const Int2 in_range = (v < 0x1p51) & (v > -0x1p51);
  if (in_range[0] && in_range[1]) {
    const Int2 bits = reinterpret_cast<Int2>(v + kShift);
    out[0] = int(bits[0]), out[1] = int(bits[1]);
  } else {
    out[0] = round_to_int(v[0]), out[1] = round_to_int(v[1]);
  }
}

// device_corner of the two vertices whose clip coordinates are c: its float
// operations lane by lane, x and y of both divided by their w at once.
[[gnu::always_inline]] inline void device_pair(const VertexPass& p, size_t i, const Double2 c[4]) {
  Float2 f[4];
  for (int r = 0; r < 4; ++r) f[r] = __builtin_convertvector(c[r], Float2);
  const Float4 ndc = Float4{f[0][0], f[0][1], -f[1][0], -f[1][1]} / Float4{f[3][0], f[3][1], f[3][0], f[3][1]};
  const Float4 half = Float4{float(p.width), float(p.width), float(p.height), float(p.height)} * 0.5f;
  const Float4 d = ndc * half + half;
  const Double2 x = __builtin_convertvector(Float2{d[0], d[1]}, Double2) * double(SUBPIXEL_ONE);
  const Double2 y = __builtin_convertvector(Float2{d[2], d[3]}, Double2) * double(SUBPIXEL_ONE);
  const Double2 z = __builtin_convertvector(f[2], Double2) / __builtin_convertvector(f[3], Double2);
  int xi[2], yi[2];
  round_pair(x, xi), round_pair(y, yi);
  for (int k = 0; k < 2; ++k) p.device[i + k] = {xi[k], yi[k], z[k]};
}

[[gnu::always_inline]] inline void transform_pair(const VertexPass& p, size_t i) {
  const Double2 mx = lanes(p.positions, i, 0), my = lanes(p.positions, i, 1), mz = lanes(p.positions, i, 2);
  Double2 w[3], c[4];
  for (int r = 0; r < 3; ++r) w[r] = affine_row(p.to_world, r, mx, my, mz);
  for (int r = 0; r < 4; ++r) c[r] = affine_row(p.to_clip, r, w[0], w[1], w[2]);
  for (int k = 0; k < 2; ++k) {
    p.clip[i + k] = {c[0][k], c[1][k], c[2][k], c[3][k]};
    if (p.world) p.world[i + k] = {w[0][k], w[1][k], w[2][k]};
  }
  if (p.device) device_pair(p, i, c);
  if (!p.vertices) return;  // raster records only
  Double2 n[3] = {};
  if (p.normals) normals_of_pair(p, i, w, n);
  Float2 wf[3], nf[3];  // rounded to float two at a time too
  for (int r = 0; r < 3; ++r)
    wf[r] = __builtin_convertvector(w[r], Float2), nf[r] = __builtin_convertvector(n[r], Float2);
  for (int k = 0; k < 2; ++k) write_vertex(p, i + k, {wf[0][k], wf[1][k], wf[2][k]}, {nf[0][k], nf[1][k], nf[2][k]});
}

}  // namespace

void run_vertex_pass(const VertexPass& in, size_t begin, size_t end) {
  // In a local: through the reference, every field would be reloaded after
  // each store (a store of a double might change a matrix, as far as the
  // compiler knows).
  const VertexPass p = in;
  size_t i = begin;
  for (; i + 2 <= end; i += 2) transform_pair(p, i);
  for (; i < end; ++i) transform_one(p, i);
}

}  // namespace vks

// The textbook's light sources and Phong reflection model against closed forms
// computed here from the formulas of textbook 18.1 (not from the shared header),
// on the CPU reference and, where a device exists, the kernels.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "reference/cpu_reference.h"
#include "support.h"

namespace vks {
namespace {

// A square in the z = 0 plane facing +z, seen by a parallel camera from +z:
// pixel (x, y) shows the point ((ndc.x) * 2, (ndc.y) * 2, 0) of the 4 x 4 window.
Mesh square() {
  Mesh m;
  m.positions = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
  add_polygon(m, {0, 1, 2, 3});
  return m;
}

FrameSettings parallel_view(std::vector<Light> lights, Material m, int size = 64) {
  FrameSettings s = test::settings(size, size, {0, 0, 5}, {0, 0, 0}, Cull::none);
  s.camera.projection = Projection::parallel;
  s.camera.window = {4, 4};
  s.materials = {m};
  s.lights = std::move(lights);
  return s;
}

glm::vec3 world_at(int x, int y, int size) {
  glm::vec2 ndc = pixel_ndc(x, y, size, size);
  return {ndc.x * 2, ndc.y * 2, 0};
}

// The linear color of every pixel, from the CPU reference; the GPU (if any)
// must agree to float rounding (pow and division differ in the last bits).
std::vector<glm::vec4> render_color(const std::vector<Mesh>& meshes, const FrameSettings& s) {
  Frame f = build_frame(meshes, s);
  FrameImages cpu = render_cpu(f);
  if (test::shared_gpu().gpu) {
    FrameImages gpu = GpuRenderer(*test::shared_gpu().gpu).render(f);
    for (size_t p = 0; p < cpu.color.size(); ++p)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(gpu.color[p][c], cpu.color[p][c], 1e-5f + 1e-5f * std::abs(cpu.color[p][c]));
  }
  return cpu.color;
}

Material material(float ka, float kd, float ks, glm::vec3 od, glm::vec3 os, float oe) {
  return {ka, kd, ks, od.x, od.y, od.z, os.x, os.y, os.z, oe, 0, 0};
}

Light directional(glm::vec3 i, glm::vec3 d) {
  d = glm::normalize(d);
  return {LIGHT_DIRECTIONAL, i.x, i.y, i.z, 0, 0, 0, d.x, d.y, d.z, 1, 0, 1, 0};
}
Light point(glm::vec3 i, glm::vec3 p, float c1, float c2) {
  return {LIGHT_POINT, i.x, i.y, i.z, p.x, p.y, p.z, 0, 0, 0, c1, c2, 1, 0};
}
Light spot(glm::vec3 i, glm::vec3 p, glm::vec3 d, float spread_deg, float le) {
  d = glm::normalize(d);
  return {LIGHT_SPOT, i.x, i.y, i.z, p.x, p.y, p.z, d.x, d.y, d.z, 1, 0, std::cos(glm::radians(spread_deg)), le};
}
Light ambient(glm::vec3 i) { return {LIGHT_AMBIENT, i.x, i.y, i.z}; }

void expect_color(glm::vec4 got, glm::vec3 want, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5 + 1e-5 * want[c]) << what << " channel " << c;
}

TEST(Lighting, DirectionalPlaneTermByTerm) {
  const glm::vec3 od(0.8f, 0.4f, 0.2f), os(0.9f, 1.0f, 0.7f), ia(0.3f, 0.2f, 0.1f), il(1.0f, 0.9f, 0.8f);
  const glm::vec3 d = glm::normalize(glm::vec3(-1, -0.5f, -2));  // the light travels along d
  const glm::vec3 n(0, 0, 1), to_light = -d, to_eye(0, 0, 1);
  const float cos_ln = glm::dot(n, to_light);
  const glm::vec3 r = 2 * cos_ln * n - to_light;
  const float cos_ra = glm::dot(r, to_eye), oe = 7.0f;
  const glm::vec3 c_a = 0.3f * ia * od, c_d = 0.6f * il * od * cos_ln, c_s = 0.25f * il * os * std::pow(cos_ra, oe);
  ASSERT_GT(cos_ra, 0.3f);
  const std::vector<Light> both{ambient(ia), directional(il, d)};
  expect_color(render_color({square()}, parallel_view(both, material(0.3f, 0, 0, od, os, oe)))[0], c_a, "ambient");
  expect_color(render_color({square()}, parallel_view(both, material(0, 0.6f, 0, od, os, oe)))[0], c_d, "diffuse");
  expect_color(render_color({square()}, parallel_view(both, material(0, 0, 0.25f, od, os, oe)))[0], c_s, "specular");
  auto all = render_color({square()}, parallel_view(both, material(0.3f, 0.6f, 0.25f, od, os, oe)));
  for (size_t p = 0; p < all.size(); p += 97) expect_color(all[p], c_a + c_d + c_s, "sum: every pixel the same");
  // A light from behind the surface leaves only the ambient term.
  auto behind = render_color(
      {square()}, parallel_view({ambient(ia), directional(il, {0, 0, 1})}, material(0.3f, 0.6f, 0.25f, od, os, oe)));
  expect_color(behind[0], c_a, "light behind");
}

TEST(Lighting, PointLightFallsOffAsOneOverC1PlusC2r) {
  const int size = 64;
  const Material m = material(0, 1, 0, glm::vec3(1), glm::vec3(1), 1);
  for (float height : {0.5f, 2.0f}) {
    const glm::vec3 lp(0.3f, -0.2f, height), i0(2, 1.5f, 1);
    const float c1 = 1.5f, c2 = 0.75f;
    auto color = render_color({square()}, parallel_view({point(i0, lp, c1, c2)}, m, size));
    for (auto [x, y] : {std::pair{32, 32}, std::pair{5, 40}, std::pair{60, 3}}) {
      glm::vec3 p = world_at(x, y, size), to_light = lp - p;
      float r = glm::length(to_light);
      glm::vec3 want = i0 / (c1 + c2 * r) * (to_light.z / r);  // kd = 1, Od = 1, N = +z
      expect_color(color[size_t(y) * size + x], want, "point light");
    }
  }
}

TEST(Lighting, SpotConeEdgeAndConcentration) {
  const int size = 128;
  const float h = 1.0f, spread = 40.0f, le = 5.0f;
  const glm::vec3 ia(0.05f), i0(1.0f);
  const Material m = material(1, 1, 0, glm::vec3(1), glm::vec3(1), 1);
  auto color =
      render_color({square()}, parallel_view({ambient(ia), spot(i0, {0, 0, h}, {0, 0, -1}, spread, le)}, m, size));
  const float edge = h * std::tan(glm::radians(spread));  // radius of the lit disk on the plane
  int inside = 0, outside = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      glm::vec3 p = world_at(x, y, size);
      float rho = glm::length(glm::vec2(p));
      glm::vec3 c(color[size_t(y) * size + x]);
      if (rho > edge + 0.02f) {
        expect_color(glm::vec4(c, 1), ia, "outside the cone: ambient only");
        ++outside;
      } else if (rho < edge - 0.02f) {
        glm::vec3 to_light = glm::vec3(0, 0, h) - p;
        float r = glm::length(to_light), cos_axis = h / r;  // cos(r, l_d)
        glm::vec3 want = ia + i0 * std::pow(cos_axis, le) * (to_light.z / r);
        expect_color(glm::vec4(c, 1), want, "inside the cone: cos^Le profile");
        ++inside;
      }
    }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

TEST(Lighting, LightsSum) {
  const Material m = material(0.2f, 0.5f, 0.3f, {0.7f, 0.6f, 0.5f}, {1, 1, 1}, 12);
  const std::vector<Light> a{ambient({0.2f, 0.2f, 0.2f}), directional({0.7f, 0.7f, 0.7f}, {0.3f, -0.4f, -1})};
  const std::vector<Light> b{point({1, 0.5f, 0.2f}, {-1, 1, 1.5f}, 1, 0.3f),
                             spot({0.8f, 0.8f, 1}, {0.5f, 0, 2}, {-0.2f, 0, -1}, 35, 3)};
  std::vector<Light> ab = a;
  ab.insert(ab.end(), b.begin(), b.end());
  auto ca = render_color({square()}, parallel_view(a, m)), cb = render_color({square()}, parallel_view(b, m)),
       cab = render_color({square()}, parallel_view(ab, m));
  for (size_t p = 0; p < cab.size(); ++p) expect_color(cab[p], glm::vec3(ca[p] + cb[p]), "sum of lights");
}

// Many lights of every type in mixed scene order: the kernels loop over each
// type's group with bounds fixed when the pipeline is made (specialization
// constants), 40 point lights being more than glslang or NIR unroll. The
// frame lit by all of them is the sum of the frames lit by each type alone.
TEST(Lighting, ManyLightsOfEveryTypeInAnyOrderSum) {
  const Material m = material(0.2f, 0.5f, 0.3f, {0.7f, 0.6f, 0.5f}, {1, 1, 1}, 12);
  std::vector<Light> all;
  for (int i = 0; i < 40; ++i) {
    const float a = 0.157f * float(i);
    all.push_back(point(glm::vec3(0.02f + 0.001f * float(i)),
                        {2 * std::cos(a), 2 * std::sin(a), 0.5f + 0.05f * float(i)}, 1, 0.2f));
    if (i % 8 == 3) all.push_back(ambient(glm::vec3(0.01f * float(i % 5 + 1))));
    if (i % 7 == 2) all.push_back(directional(glm::vec3(0.05f), {0.1f * float(i % 3), -0.2f, -1}));
    if (i % 9 == 5) all.push_back(spot(glm::vec3(0.3f), {0.2f * float(i % 4), 0, 2}, {0, 0, -1}, 30, 2));
  }
  std::vector<glm::vec4> sum(64 * 64, glm::vec4(0));
  for (uint type : {LIGHT_AMBIENT, LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT}) {
    std::vector<Light> some;
    for (const Light& l : all)
      if (l.type == type) some.push_back(l);
    ASSERT_FALSE(some.empty());
    auto c = render_color({square()}, parallel_view(some, m));
    for (size_t p = 0; p < c.size(); ++p) sum[p] += c[p];
  }
  auto c = render_color({square()}, parallel_view(all, m));
  for (size_t p = 0; p < c.size(); ++p) expect_color(c[p], glm::vec3(sum[p]), "all lights: the sum of each type's");
}

// One triangle with three different vertex normals under a point light.
TEST(Lighting, FlatIsTheMeanOfTheVertexColorsGouraudInterpolates) {
  Mesh t;
  t.positions = {{-1.5f, -1.5f, 0}, {1.5f, -1.2f, 0}, {0, 1.6f, 0}};
  t.normals = {glm::normalize(glm::vec3(-0.5f, 0, 1)), glm::normalize(glm::vec3(0.4f, -0.3f, 1)),
               glm::normalize(glm::vec3(0, 0.6f, 1))};
  t.triangles = {{0, 1, 2}};
  const Material m = material(0.1f, 0.6f, 0.3f, {0.9f, 0.5f, 0.3f}, {1, 1, 1}, 10);
  const Light l = point({1.5f, 1.5f, 1.5f}, {0.5f, 0.4f, 2}, 1, 0.2f);
  glm::vec3 vc[3];
  for (int i = 0; i < 3; ++i) {  // the textbook's model at each vertex, A = +z for the parallel camera
    glm::vec3 to_l = glm::vec3(0.5f, 0.4f, 2) - t.positions[i];
    float r = glm::length(to_l);
    to_l /= r;
    glm::vec3 n = t.normals[i], ie = glm::vec3(1.5f) / (1 + 0.2f * r);
    float cos_ln = glm::dot(n, to_l);
    glm::vec3 refl = 2 * cos_ln * n - to_l;
    vc[i] = 0.6f * ie * glm::vec3(0.9f, 0.5f, 0.3f) * cos_ln + 0.3f * ie * std::pow(std::max(refl.z, 0.0f), 10.0f);
  }
  FrameSettings s = parallel_view({l}, m);
  s.shading = Shading::flat;
  auto flat = render_color({t}, s);
  s.shading = Shading::gouraud;
  auto gouraud = render_color({t}, s);
  int checked = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      glm::vec3 p = world_at(x, y, 64);
      // Barycentrics of p (the parallel view makes them affine in the image).
      glm::vec2 a(t.positions[0]), b(t.positions[1]), c(t.positions[2]), q(p);
      float det = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      float w1 = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / det;
      float w2 = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / det;
      float w0 = 1 - w1 - w2;
      if (std::min({w0, w1, w2}) < 0.02f) continue;  // well inside
      expect_color(flat[size_t(y) * 64 + x], (vc[0] + vc[1] + vc[2]) / 3.0f, "flat");
      expect_color(gouraud[size_t(y) * 64 + x], w0 * vc[0] + w1 * vc[1] + w2 * vc[2], "gouraud");
      ++checked;
    }
  EXPECT_GT(checked, 200);
}

TEST(Lighting, GouraudIsPerspectiveCorrect) {
  // A floor seen at a grazing angle: halfway up the image is not halfway along
  // the floor, and the interpolated vertex colors must follow the floor.
  Mesh floor;
  floor.positions = {{-1, 0, 1}, {1, 0, 1}, {1, 0, -9}, {-1, 0, -9}};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  FrameSettings s = test::settings(32, 64, {0, 1, 2}, {0, 0, -4}, Cull::none);
  s.lights = {point({1, 1, 1}, {0, 3, 1}, 1, 0)};
  s.materials = {material(0, 1, 0, glm::vec3(1), glm::vec3(1), 1)};
  s.shading = Shading::gouraud;
  auto gouraud = render_color({floor}, s);
  s.shading = Shading::phong;
  Frame f = build_frame({floor}, s);
  // Gouraud color at a pixel: the vertex colors weighted by the pixel's
  // perspective-correct barycentrics, found here by casting the pixel's ray.
  glm::dmat4 inv = glm::inverse(projection_matrix(s.camera, 0.5) * view_matrix(s.camera));
  int checked = 0;
  for (int y = 34; y < 64; y += 3) {
    glm::vec2 ndc = pixel_ndc(16, y, 32, 64);
    glm::dvec4 a = inv * glm::dvec4(ndc, 1, 1), b = inv * glm::dvec4(ndc, 0.5, 1);
    glm::dvec3 o = glm::dvec3(a) / a.w, d = glm::dvec3(b) / b.w - o;
    double t = -o.y / d.y;
    glm::dvec3 hit = o + t * d;
    if (hit.z < -9 || hit.z > 1) continue;
    auto vertex_color = [&](glm::vec3 v) {
      glm::vec3 to_l = glm::vec3(0, 3, 1) - v;
      float r = glm::length(to_l);
      return glm::vec3(1) * (to_l.y / r);  // kd = 1, Od = 1, N = +y, C1 = 1, C2 = 0
    };
    // Triangle (0, 1, 2) or (0, 2, 3): barycentrics in the floor plane (x, z).
    const glm::vec3* P = floor.positions.data();
    glm::uvec3 tri =
        hit.x + 0.8 + 0.2 * hit.z > 0 ? glm::uvec3(0, 1, 2) : glm::uvec3(0, 2, 3);  // side of the diagonal 0-2
    glm::dvec2 A(P[tri.x].x, P[tri.x].z), B(P[tri.y].x, P[tri.y].z), C(P[tri.z].x, P[tri.z].z), Q(hit.x, hit.z);
    double det = (B.x - A.x) * (C.y - A.y) - (B.y - A.y) * (C.x - A.x);
    double w1 = ((Q.x - A.x) * (C.y - A.y) - (Q.y - A.y) * (C.x - A.x)) / det;
    double w2 = ((B.x - A.x) * (Q.y - A.y) - (B.y - A.y) * (Q.x - A.x)) / det;
    if (std::min({1 - w1 - w2, w1, w2}) < 0.01) continue;
    glm::vec3 want = float(1 - w1 - w2) * vertex_color(P[tri.x]) + float(w1) * vertex_color(P[tri.y]) +
                     float(w2) * vertex_color(P[tri.z]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gouraud[size_t(y) * 32 + 16][c], want[c], 1e-4) << "row " << y;
    ++checked;
  }
  EXPECT_GT(checked, 5);
  EXPECT_GT(f.stats.clipped, 0u) << "the near end of the floor crosses the guard band";
}

// The 8-bit encode (shade.h) against the sRGB curve (IEC 61966-2-1) in double
// precision, for every float of the curve's power segment (70 million) and a
// sample of the linear one: the rounded code, wrong only where the curve is
// within 2e-5 of a rounding tie (where float arithmetic cannot decide; the
// pow() form it replaced erred there too).
TEST(ToneMap, EightBitSrgbIsTheRoundedCurveForEveryFloat) {
  auto exact = [](float c) {
    const double d = c;
    return d <= 0.0031308 ? 255 * 12.92 * d : 255 * (1.055 * std::pow(d, 1 / 2.4) - 0.055);
  };
  size_t wrong = 0, near_tie = 0;
  auto check = [&](float c) {
    const double v = exact(c);
    if (srgb8(c) == uint32_t(std::floor(v + 0.5))) return;
    ++(std::abs(v - std::floor(v) - 0.5) < 2e-5 ? near_tie : wrong);
  };
  const uint32_t knee = std::bit_cast<uint32_t>(0.0031308f), one = std::bit_cast<uint32_t>(1.0f);
  for (uint32_t b = knee + 1; b <= one; ++b) check(std::bit_cast<float>(b));
  for (uint32_t b = 0; b <= knee; b += 101) check(std::bit_cast<float>(b));
  EXPECT_EQ(wrong, 0u);
  EXPECT_LT(near_tie, 1000u) << "of 70 million";
  EXPECT_EQ(srgb8(-1.0f), 0u);
  EXPECT_EQ(srgb8(2.0f), 255u);
  EXPECT_EQ(srgb8(1.0f), 255u);
  EXPECT_EQ(pack_srgb8(glm::vec3(0.0f, 0.5f, 1.0f)), 0xffff'bc'00u);  // 0.5 -> 187.516 -> 188
}

}  // namespace
}  // namespace vks

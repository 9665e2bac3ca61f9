// Texture mapping against closed forms (textbook 18.4): mip levels are exact box
// filters, a texture at 1:1 comes back texel for texel, a minified checker
// averages to its mean instead of aliasing, procedural textures follow their
// formulas, a height ramp tilts the normal by the analytic angle, and the GPU
// agrees with the CPU reference within one 8-bit step.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference/cpu_reference.h"
#include "support.h"
#include "scene/texture.h"
#include "shaders/shared/texture_sample.h"

namespace vks {
namespace {

float srgb8_to_linear(int k) { return srgb_to_linear(k / 255.0f); }
int linear_to_srgb8(float c) { return int(linear_to_srgb(c) * 255.0f + 0.5f); }

// The square [0, size]^2 in the z = 0 plane, s along x, t = 0 at the top (y = size).
Mesh textured_square(float size, uint32_t material = 0) {
  Mesh m;
  m.positions = {{0, 0, 0}, {size, 0, 0}, {size, size, 0}, {0, size, 0}};
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  add_polygon(m, {0, 1, 2, 3});
  m.material = material;
  return m;
}

// A parallel camera looking down -z at the square, one pixel per `size / pixels`.
FrameSettings square_view(float size, int pixels) {
  FrameSettings s;
  s.width = s.height = pixels;
  s.camera.projection = Projection::parallel;
  s.camera.eye = {size / 2, size / 2, 10}, s.camera.target = {size / 2, size / 2, 0};
  s.camera.window = {size, size}, s.camera.near = 1, s.camera.far = 20;
  return s;
}

// Unlit: C = ka Ia Od with ka = Ia = 1 shows the texture's color itself.
Material unlit(uint32_t texture) {
  Material m = FrameSettings::default_material();
  m.ka = 1, m.kd = 0, m.ks = 0;
  m.texture = texture;
  return m;
}

std::shared_ptr<TextureSet> one_texture(int w, int h, const std::vector<glm::vec4>& texels, TextureKind kind,
                                        uint address = TEX_ADDRESS_REPEAT) {
  auto set = std::make_shared<TextureSet>();
  add_texture(*set, w, h, texels, kind, address, "test");
  return set;
}

// Renders on the CPU and, where there is a device, on the GPU too; the two
// agree within one 8-bit step everywhere.
FrameImages render_both(const Frame& f, bool aovs = false) {
  FrameImages cpu = render_cpu(f, aovs);
  if (Gpu* gpu = test::shared_gpu().gpu.get()) {
    const uint64_t before = gpu->validation_messages();
    FrameImages g = GpuRenderer(*gpu).render(f, aovs);
    int worst = 0;
    for (size_t p = 0; p < cpu.rgba8.size(); ++p)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(int((cpu.rgba8[p] >> (8 * k)) & 255) - int((g.rgba8[p] >> (8 * k)) & 255)));
    EXPECT_LE(worst, 1) << "GPU and CPU reference differ";
    EXPECT_EQ(gpu->validation_messages(), before);
  } else if (test::in_ci()) {
    ADD_FAILURE() << "CI=true and no Vulkan device";
  }
  return cpu;
}

int channel(uint32_t rgba, int k) { return int((rgba >> (8 * k)) & 255u); }

// Repeat addressing tiles the texture: a bilinear lookup far outside [0, 1)
// (tiled coordinates, both signs) blends the same four texels, i mod n, as
// one inside it, the last and first texels across the seam. Texel values are
// multiples of 1/16 (exact in half floats); the coordinates' float rounding
// at |st| < 64 moves a sample by under 1e-5 texels, so the blend is within
// 1e-4 of the exact one.
TEST(Textures, RepeatAddressingBlendsTexelsModuloTheSize) {
  std::mt19937 rng(5);
  for (glm::ivec2 size : {glm::ivec2(5, 3), glm::ivec2(8, 4), glm::ivec2(1, 7)}) {
    std::vector<glm::vec4> texels(size.x * size.y);
    for (glm::vec4& t : texels) t = glm::vec4(float(rng() % 17), float(rng() % 17), float(rng() % 17), 16) / 16.0f;
    auto set = one_texture(size.x, size.y, texels, TextureKind::color);
    const TextureInfo& info = set->infos[0];
    auto texel = [&](int x, int y) {
      return texels[((y % size.y) + size.y) % size.y * size.x + ((x % size.x) + size.x) % size.x];
    };
    for (int k = 0; k < 20000; ++k) {
      // Texel (i, j) of tile (tx, ty), offset (fx, fy) towards the next texel.
      const int i = int(rng() % size.x), j = int(rng() % size.y), tx = int(rng() % 120) - 60,
                ty = int(rng() % 120) - 60;
      const float fx = float(rng() % 17) / 16.0f, fy = float(rng() % 17) / 16.0f;
      const glm::vec2 st(tx + (i + 0.5f + fx) / size.x, ty + (j + 0.5f + fy) / size.y);
      const glm::vec4 top = glm::mix(texel(i, j), texel(i + 1, j), fx);
      const glm::vec4 bottom = glm::mix(texel(i, j + 1), texel(i + 1, j + 1), fx);
      const glm::vec4 want = glm::mix(top, bottom, fy);
      const glm::vec4 got =
          bilinear(texture_head(info), TEX_FORMAT_RGBA16F, info.level_offset[0], 0, st, set->texels.data());
      for (int c = 0; c < 4; ++c)
        ASSERT_NEAR(got[c], want[c], 1e-4f)
            << size.x << "x" << size.y << " at " << st.x << ", " << st.y << " channel " << c;
    }
  }
}

TEST(Mipmaps, LevelsAreExactBoxFilters) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<glm::vec4> img(8 * 8);
  for (auto& t : img) t = {u(rng), u(rng), u(rng), 1};
  auto levels = mip_chain(8, 8, img);
  ASSERT_EQ(levels.size(), 4u);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      glm::vec4 mean = (img[2 * y * 8 + 2 * x] + img[2 * y * 8 + 2 * x + 1] + img[(2 * y + 1) * 8 + 2 * x] +
                        img[(2 * y + 1) * 8 + 2 * x + 1]) /
                       4.0f;
      EXPECT_NEAR(levels[1][y * 4 + x].r, mean.r, 1e-6f);
    }
  glm::vec4 all(0);
  for (auto& t : img) all += t / 64.0f;
  EXPECT_NEAR(levels[3][0].g, all.g, 1e-5f);

  // Odd sizes: 5 texels become 2, each the average over 2.5 texels, the middle one shared.
  std::vector<glm::vec4> row = {{1, 0, 0, 0}, {2, 0, 0, 0}, {3, 0, 0, 0}, {4, 0, 0, 0}, {5, 0, 0, 0}};
  auto odd = mip_chain(5, 1, row);
  ASSERT_EQ(odd.size(), 3u);  // 5, 2, 1
  EXPECT_NEAR(odd[1][0].r, (1 + 2 + 0.5f * 3) / 2.5f, 1e-6f);
  EXPECT_NEAR(odd[1][1].r, (0.5f * 3 + 4 + 5) / 2.5f, 1e-6f);
  EXPECT_NEAR(odd[2][0].r, 3.0f, 1e-6f);  // the mean survives every level
}

TEST(Textures, OneToOneReproducesEveryTexel) {
  const int n = 64;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<glm::ivec3> srgb(n * n);
  std::vector<glm::vec4> linear(n * n);
  for (int i = 0; i < n * n; ++i) {
    srgb[i] = {byte(rng), byte(rng), byte(rng)};
    linear[i] = {srgb8_to_linear(srgb[i].x), srgb8_to_linear(srgb[i].y), srgb8_to_linear(srgb[i].z), 1};
  }
  for (Shading shading : {Shading::phong, Shading::gouraud, Shading::flat}) {
    FrameSettings s = square_view(float(n), n);
    s.textures = one_texture(n, n, linear, TextureKind::color);
    s.materials = {unlit(1)};
    s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}};
    s.shading = shading;
    FrameImages im = render_both(build_frame({textured_square(float(n))}, s));
    int wrong = 0;
    for (int p = 0; p < n * n; ++p)
      for (int k = 0; k < 3; ++k) wrong += channel(im.rgba8[p], k) != srgb[p][k];
    EXPECT_EQ(wrong, 0) << "shading " << int(shading);
  }
}

// A checker of 4 x 4-texel squares, black and white, shifted by `shift`
// texels: its mean is linear 0.5.
std::vector<glm::vec4> checker64(int shift = 0) {
  std::vector<glm::vec4> t(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      t[y * 64 + x] = glm::vec4(glm::vec3((((x + shift) / 4 + (y + shift) / 4) % 2) ? 1.0f : 0.0f), 1);
  return t;
}

TEST(Textures, MinifiedCheckerAveragesToItsMean) {
  const int mean = linear_to_srgb8(0.5f);
  // Eight texels per pixel: every pixel covers two periods and shows the mean.
  // (One sample per pixel would land on the same phase each time: the pixel
  // centres fall at texels 8 i + 4, inside squares of the shifted checker, so
  // a nearest or bilinear lookup shows all black or all white.)
  for (int aniso : {1, 8}) {
    FrameSettings s = square_view(64, 64);
    s.textures = one_texture(64, 64, checker64(2), TextureKind::color);
    s.materials = {unlit(1)};
    s.materials[0].uv_scale_s = s.materials[0].uv_scale_t = 8;
    s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}};
    s.max_anisotropy = aniso;
    FrameImages im = render_both(build_frame({textured_square(64)}, s));
    int off = 0;
    for (uint32_t px : im.rgba8) off += std::abs(channel(px, 0) - mean) > 2;
    EXPECT_EQ(off, 0) << "anisotropy " << aniso;
  }
}

TEST(Textures, CheckerFloorToTheHorizonDoesNotAlias) {
  // A floor 400 units deep, the checker repeated 300 times across it, seen at a
  // grazing angle: where even the narrow side of a pixel's footprint spans two
  // periods (16 texels), the pixel shows the mean within 2/255.
  Mesh floor = textured_square(400);
  floor.positions = {{-200, 0, 0}, {200, 0, 0}, {200, 0, -400}, {-200, 0, -400}};
  for (auto& n : floor.normals) n = {0, 1, 0};
  const float kRepeats = 300;
  for (int aniso : {1, 8}) {
    FrameSettings s;
    s.width = 160, s.height = 120;
    s.camera.eye = {0, 2, 1}, s.camera.target = {0, 1.6f, -10};
    s.camera.near = 0.5f, s.camera.far = 500;
    s.textures = one_texture(64, 64, checker64(), TextureKind::color);
    s.materials = {unlit(1)};
    s.materials[0].uv_scale_s = s.materials[0].uv_scale_t = kRepeats;
    s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}};
    s.max_anisotropy = aniso;
    Frame f = build_frame({floor}, s);
    FrameImages im = render_both(f);
    int checked = 0, off = 0;
    for (int p = 0; p < s.width * s.height; ++p) {
      uint id = key_id(im.zbuf[p]);
      if (!id) continue;
      const TriShade& t = f.shade[id - 1];
      glm::vec2 ndc = pixel_ndc(p % s.width, p / s.width, s.width, s.height);
      glm::vec3 dx, dy;
      barycentric_steps(t, ndc, s.width, s.height, dx, dy);
      glm::vec2 st[3] = {vertex_st(f.vertices[t.v0]), vertex_st(f.vertices[t.v1]), vertex_st(f.vertices[t.v2])};
      glm::vec2 sx = (st[0] * dx.x + st[1] * dx.y + st[2] * dx.z) * kRepeats * 64.0f;
      glm::vec2 sy = (st[0] * dy.x + st[1] * dy.y + st[2] * dy.z) * kRepeats * 64.0f;
      if (std::min(glm::length(sx), glm::length(sy)) < 16) continue;
      ++checked;
      off += std::abs(channel(im.rgba8[p], 0) - linear_to_srgb8(0.5f)) > 2;
    }
    EXPECT_GT(checked, 500);
    EXPECT_EQ(off, 0) << "anisotropy " << aniso << ", of " << checked;
  }
}

// Turbulence 0 leaves the formulas bare: wood's weight is frac(r)^3 with r the
// distance from the y axis in texture units, marble's (1 - (1 + sin 2 pi x) / 2)^4.
TEST(Procedural, WoodAndMarbleFollowTheirFormulas) {
  for (uint type : {PROC_WOOD, PROC_MARBLE, PROC_CHECKER}) {
    Mesh floor = textured_square(4);
    floor.positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}};
    for (auto& n : floor.normals) n = {0, 1, 0};
    FrameSettings s;
    s.width = s.height = 128;
    s.camera.projection = Projection::parallel;
    s.camera.eye = {0, 10, 0}, s.camera.target = {0, 0, 0}, s.camera.up = {0, 0, -1};
    s.camera.window = {4, 4}, s.camera.near = 1, s.camera.far = 20;
    Material m = unlit(0);
    m.odr = m.odg = m.odb = 1.0f;
    m.od2r = m.od2g = m.od2b = 0.0f;
    m.procedural = type;
    m.proc_scale = type == PROC_CHECKER ? 8.0f : 1.5f;
    m.turbulence = 0;
    s.materials = {m};
    s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}};
    FrameImages im = render_both(build_frame({floor}, s));
    int checked = 0, off = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) {
        glm::vec3 p(-2 + 4 * (x + 0.5f) / 128, 0, -2 + 4 * (y + 0.5f) / 128);
        glm::vec3 q = p * m.proc_scale;
        float k, slope;  // the weight, and its change per pixel (to skip edges)
        if (type == PROC_WOOD) {
          float r = std::hypot(q.x, q.z), f = r - std::floor(r);
          k = f * f * f, slope = 3 * f * f * 4 * m.proc_scale / 128;
          if (f > 0.97f || f < 0.03f) continue;
        } else if (type == PROC_MARBLE) {
          float v = 1 - (0.5f + 0.5f * std::sin(6.2831853f * q.x));
          k = std::pow(v, 4.0f), slope = 4 * std::pow(v, 3.0f) * 3.1416f * 4 * m.proc_scale / 128;
        } else {
          float u = (x + 0.5f) / 128 * 8, v = (y + 0.5f) / 128 * 8;  // s, t times the squares per unit
          if (std::abs(u - std::round(u)) < 0.1f || std::abs(v - std::round(v)) < 0.1f) continue;
          k = (int(std::floor(u)) + int(std::floor(v))) % 2 ? 1.0f : 0.0f, slope = 0;
        }
        ++checked;
        float want = 1 - k;  // Od = 1 blended towards the second color 0
        int tol = 1 + int(std::ceil(slope * 255));
        off += std::abs(channel(im.rgba8[y * 128 + x], 0) - linear_to_srgb8(want)) > tol + 1;
      }
    EXPECT_GT(checked, 8000) << type;
    EXPECT_EQ(off, 0) << "type " << type << ", of " << checked;
  }
}

TEST(Bump, LinearRampTiltsTheNormalByTheAnalyticAngle) {
  // Heights k / 255 at texel k of 256: dh/ds = 256 / 255 between the texel
  // centres. Over a square of side L, F = b h rises by b (256/255) / L per
  // unit x, so the normal tilts towards -x by atan of that.
  const float side = 4, b = 1.5f;
  std::vector<glm::vec4> ramp(256 * 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 256; ++x) ramp[y * 256 + x] = glm::vec4(x / 255.0f);
  for (Shading shading : {Shading::phong}) {
    FrameSettings s = square_view(side, 128);
    s.textures = one_texture(256, 4, ramp, TextureKind::height, TEX_ADDRESS_CLAMP);
    Material m = unlit(0);
    m.bump = 1, m.bump_scale = b;
    s.materials = {m};
    s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}};
    s.shading = shading;
    FrameImages im = render_both(build_frame({textured_square(side)}, s), true);
    const double want = std::atan(b * 256.0 / 255.0 / side);
    double worst = 0;
    for (int y = 8; y < 120; ++y)
      for (int x = 8; x < 120; ++x) {
        const AovTexel& a = im.aovs[y * 128 + x];
        ASSERT_LT(a.nx, 0.0f);
        EXPECT_NEAR(a.ny, 0.0f, 1e-5f);
        worst = std::max(worst, std::abs(std::atan2(-double(a.nx), double(a.nz)) - want));
      }
    EXPECT_LT(worst, 1e-4) << "radians; want " << want;
  }
}

}  // namespace
}  // namespace vks

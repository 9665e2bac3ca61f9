// Shadow maps against known geometry: seen from straight above, a ground
// point is in shadow exactly when the segment from it towards the light
// passes through the box. Away from the outline (one pixel plus the filter's
// width) the picture must say the same, for a directional light, a spot and
// a point light whose six faces all look at the ground.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/cpu_reference.h"
#include "scene/prototypes.h"
#include "support.h"

#include <glm/gtc/matrix_transform.hpp>

namespace vks {
namespace {

const glm::vec3 kBoxLo(-0.5f, 1.0f, -0.5f), kBoxHi(0.5f, 2.0f, 0.5f);

// Does the segment from p towards the light (a direction, or a point) cross the box?
bool blocked(glm::vec3 p, const Light& l) {
  glm::vec3 d = l.type == LIGHT_DIRECTIONAL ? -glm::vec3(l.dx, l.dy, l.dz) : glm::vec3(l.px, l.py, l.pz) - p;
  float t_max = l.type == LIGHT_DIRECTIONAL ? 1e9f : 1.0f, t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12f) {
      if (p[a] < kBoxLo[a] || p[a] > kBoxHi[a]) return false;
      continue;
    }
    float u = (kBoxLo[a] - p[a]) / d[a], v = (kBoxHi[a] - p[a]) / d[a];
    t0 = std::max(t0, std::min(u, v)), t1 = std::min(t1, std::max(u, v));
  }
  return t0 < t1;
}

struct Outcome {
  int checked = 0, wrong = 0, shadowed = 0;
};

// The 8 x 8 ground square around the origin, facing up, and a prototype.
Mesh ground_square() {
  Mesh ground;
  ground.positions = {{-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}};
  add_polygon(ground, {0, 1, 2, 3});
  return ground;
}
Mesh prototype(PrototypeKind kind) {
  Prototype p;
  p.kind = kind;
  return make_prototype(p);
}

Outcome check(const Light& light, float margin, bool enabled = true, int pcf = 1) {
  const Mesh ground = ground_square();
  Mesh box = prototype(PrototypeKind::cube);
  box.model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 1.5f, 0)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  FrameSettings s;
  s.width = s.height = 256;
  s.camera.projection = Projection::parallel;
  s.camera.eye = {0, 10, 0}, s.camera.target = {0, 0, 0}, s.camera.up = {0, 0, -1};
  s.camera.window = {8, 8}, s.camera.near = 1, s.camera.far = 20;
  s.materials = {Material{0.2f, 0.8f, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0}};
  Light l = light;
  l.shadow_maps = 1;  // casts
  s.lights = {Light{LIGHT_AMBIENT, 1, 1, 1}, l};
  s.shadows.enabled = enabled;
  s.shadows.pcf = pcf;
  Frame f = build_frame({ground, box}, s);
  FrameImages im = render_cpu(f);
  if (test::shared_gpu().gpu) {
    FrameImages g = GpuRenderer(*test::shared_gpu().gpu).render(f);
    EXPECT_TRUE(g.zbuf == im.zbuf);
    size_t differ = 0;
    for (size_t q = 0; q < g.rgba8.size(); ++q) differ += g.rgba8[q] != im.rgba8[q];
    EXPECT_LE(differ, g.rgba8.size() / 1000) << "GPU and CPU shadows";
  }
  Outcome out;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      size_t q = size_t(y) * 256 + x;
      if (key_id(im.zbuf[q]) > 2) continue;  // the box, not the ground
      glm::vec3 g((x + 0.5f) / 32 - 4, 0, (y + 0.5f) / 32 - 4);
      bool in = blocked(g, l), sure = true;
      for (int k = 0; k < 16 && sure; ++k) {
        float a = 6.2831853f * k / 16;
        sure = blocked(g + margin * glm::vec3(std::cos(a), 0, std::sin(a)), l) == in;
      }
      // Where the light is outside a spot's cone there is nothing to test.
      glm::vec3 to_light;
      glm::vec3 ie = incident_light(l, g, to_light);
      if (!sure || ie.r <= 0) continue;
      // Lit: ambient 0.2 plus a diffuse term; shadowed: the ambient 0.2 alone.
      bool dark = im.color[q].r < 0.2f + 0.5f * 0.8f * ie.r * glm::dot(to_light, glm::vec3(0, 1, 0));
      ++out.checked;
      out.shadowed += in;
      out.wrong += dark != (in && enabled);
    }
  return out;
}

// One pixel (1/32) plus the filter's 3 texels and the bias, in world units.
constexpr float kMargin = 1.0f / 32 + 0.04f;

TEST(Shadows, DirectionalBoxShadowLiesWhereTheProjectionPutsIt) {
  glm::vec3 d = glm::normalize(glm::vec3(0.9f, -1.0f, 0.6f));
  Outcome o = check(Light{LIGHT_DIRECTIONAL, 1, 1, 1, 0, 0, 0, d.x, d.y, d.z, 1, 0}, kMargin);
  EXPECT_GT(o.checked, 40000);
  EXPECT_GT(o.shadowed, 2000);
  EXPECT_EQ(o.wrong, 0);
}

TEST(Shadows, SpotShadow) {
  glm::vec3 d = glm::normalize(glm::vec3(-0.1f, -1.0f, 0.05f));
  Outcome o = check(
      Light{LIGHT_SPOT, 1, 1, 1, 0.6f, 4.0f, -0.3f, d.x, d.y, d.z, 1, 0, std::cos(glm::radians(45.0f)), 2}, kMargin);
  EXPECT_GT(o.checked, 20000);
  EXPECT_GT(o.shadowed, 2000);
  EXPECT_EQ(o.wrong, 0);
}

TEST(Shadows, PointLightSixFacesWithoutSeams) {
  // Low over the ground, so that the ground is seen through five of the six
  // faces and their borders cross it.
  Outcome o = check(Light{LIGHT_POINT, 1, 1, 1, 0.9f, 2.6f, 0.7f, 0, 0, 0, 1, 0}, kMargin + 0.02f);
  EXPECT_GT(o.checked, 40000);
  EXPECT_GT(o.shadowed, 2000);
  EXPECT_EQ(o.wrong, 0);
}

// The filter's radius is a specialization constant of the shading kernel: a
// single sample and a 7 x 7 filter match the reference as the default 3 x 3
// does, and the shadow stays where the projection puts it (the margin grows
// with the filter).
TEST(Shadows, FilterRadiiZeroAndThree) {
  glm::vec3 d = glm::normalize(glm::vec3(0.9f, -1.0f, 0.6f));
  for (int pcf : {0, 3}) {
    Outcome o = check(Light{LIGHT_DIRECTIONAL, 1, 1, 1, 0, 0, 0, d.x, d.y, d.z, 1, 0},
                      1.0f / 32 + 0.04f * float(2 * pcf + 1) / 3, true, pcf);
    EXPECT_GT(o.checked, 40000) << "pcf " << pcf;
    EXPECT_GT(o.shadowed, 1500) << "pcf " << pcf;
    EXPECT_EQ(o.wrong, 0) << "pcf " << pcf;
  }
}

TEST(Shadows, SwitchedOffEverythingIsLit) {
  glm::vec3 d = glm::normalize(glm::vec3(0.9f, -1.0f, 0.6f));
  Outcome o = check(Light{LIGHT_DIRECTIONAL, 1, 1, 1, 0, 0, 0, d.x, d.y, d.z, 1, 0}, kMargin, false);
  EXPECT_GT(o.shadowed, 2000);
  EXPECT_EQ(o.wrong, 0);
}

// Pass 1 takes the tile path (shadow_tiles.comp) where a map's tiles list few
// triangles, and raster.comp where they list many: both leave the keys the
// CPU reference's rasterization leaves, bit for bit, in every map (a spot's
// one and a point light's six, of a sphere over the ground).
TEST(Shadows, MapsOnTheTilePathEqualTheRasterizedOnes) {
  if (!test::shared_gpu().gpu) GTEST_SKIP() << "no Vulkan device";
  Mesh ball = prototype(PrototypeKind::sphere);
  ball.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 1.2f, -0.2f));
  FrameSettings s;
  s.width = s.height = 96;
  s.camera.eye = {0, 6, 6}, s.camera.target = {0, 0, 0}, s.camera.near = 1, s.camera.far = 20;
  s.materials = {Material{0.2f, 0.8f, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0}};
  glm::vec3 d = glm::normalize(glm::vec3(-0.1f, -1.0f, 0.05f));
  Light spot{LIGHT_SPOT, 1, 1, 1, 0.6f, 4.0f, -0.3f, d.x, d.y, d.z, 1, 0, std::cos(glm::radians(45.0f)), 2};
  Light point{LIGHT_POINT, 1, 1, 1, 0.9f, 2.6f, 0.7f, 0, 0, 0, 1, 0};
  spot.shadow_maps = point.shadow_maps = 1;
  s.lights = {spot, point};
  s.shadows.resolution = 256;
  Frame f = build_frame({ground_square(), ball}, s);
  ASSERT_EQ(f.shadow_frames.size(), 7u);
  // The depths, the keys' high words: the lookups read nothing else, and
  // the tile path leaves which triangle it is (the low word) 0.
  auto depths = [](const std::vector<uint64_t>& keys) {
    std::vector<uint32_t> high(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) high[i] = uint32_t(keys[i] >> 32);
    return high;
  };
  const std::vector<uint32_t> reference = depths(render_cpu(f).shadow_texels);
  size_t drawn = 0;
  for (uint32_t depth : reference) drawn += depth != 0;
  EXPECT_GT(drawn, reference.size() / 4);
  for (const Frame& sf : f.shadow_frames) EXPECT_FALSE(sf.tiles.empty()) << "the tile path";
  EXPECT_TRUE(depths(GpuRenderer(*test::shared_gpu().gpu).render(f, false, true).shadow_texels) == reference);
  for (Frame& sf : f.shadow_frames) {  // the same maps rasterized
    sf.tiles.clear(), sf.tile_tris.clear(), sf.tiles_in_group = {};
    make_raster_jobs(sf, sf.jobs);
  }
  EXPECT_TRUE(depths(GpuRenderer(*test::shared_gpu().gpu).render(f, false, true).shadow_texels) == reference);
}

}  // namespace
}  // namespace vks

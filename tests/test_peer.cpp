// A peer rasterizer no one here wrote: lavapipe's graphics pipeline (or any
// Vulkan GPU's) draws the same clip-space triangles with a hardware depth
// test. Both snap to 8 subpixel bits and use the top-left rule, so coverage of
// unclipped triangles without depth ties must agree on every pixel; depth is
// interpolated from unsnapped floats there, so near-ties may go either way.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "app/render.h"
#include "reference/cpu_reference.h"
#include "scene/scene.h"
#include "support.h"

namespace vks {
namespace {

// Random triangles each inside its own depth slab: no two triangles come
// within a slab's gap of each other in depth, so there are no ties. They stay
// inside the image too: lavapipe clips triangles that cross its edges, which
// moves their vertices by a rounding step.
Mesh layered_soup(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.55f, 0.55f), d(-0.45f, 0.45f), tilt(-0.02f, 0.02f);
  std::vector<glm::vec3> p;
  for (int i = 0; i < count; ++i) {
    float z = -1.0f + 2.0f * i / count;
    glm::vec3 c(u(rng), u(rng), z);
    for (int k = 0; k < 3; ++k) p.push_back(c + glm::vec3(d(rng), d(rng), tilt(rng) / count));
  }
  return test::single(p, false);
}

double agreement(Gpu& gpu, const std::vector<Mesh>& meshes, const FrameSettings& s, size_t* covered) {
  FrameImages ours = GpuRenderer(gpu).render(build_frame(meshes, s));
  PeerImages peer = render_peer(gpu, test::peer_vertices(meshes, s), s.width, s.height, s.cull == Cull::back);
  size_t same = 0;
  *covered = 0;
  for (size_t p = 0; p < peer.ids.size(); ++p) {
    same += key_id(ours.zbuf[p]) == peer.ids[p];
    *covered += peer.ids[p] != 0;
  }
  return double(same) / double(peer.ids.size());
}

class Peer : public test::GpuTest {};

TEST_F(Peer, UnclippedTrianglesWithoutTiesAgreeEverywhere) {
  for (Projection proj : {Projection::perspective, Projection::parallel}) {
    FrameSettings s = test::settings(320, 240, {0, 0, 3.5f}, {0, 0, 0}, Cull::none);
    s.camera.projection = proj;
    s.camera.window = {3.2f, 2.4f};
    size_t covered;
    double a = agreement(*gpu, {layered_soup(1500, proj == Projection::parallel ? 2 : 1)}, s, &covered);
    EXPECT_EQ(a, 1.0) << "fraction of pixels with the same id";
    EXPECT_GT(covered, 320u * 240u / 5);
    Frame f = build_frame({layered_soup(1500, 1)}, s);
    EXPECT_EQ(f.stats.clipped, 0u) << "the case must be unclipped";
    for (const RasterTri& t : f.tris)
      for (int k : {0, 1, 2}) {
        int x = k == 0 ? t.x0 : k == 1 ? t.x1 : t.x2, y = k == 0 ? t.y0 : k == 1 ? t.y1 : t.y2;
        ASSERT_TRUE(x >= 0 && x <= 320 * 256 && y >= 0 && y <= 240 * 256) << "inside the image";
      }
  }
}

TEST_F(Peer, ClosedMeshWithBackFaceCulling) {
  size_t covered;
  double a = agreement(*gpu, {test::sphere(48, 64, 1.0f)}, test::settings(400, 300, {0.7f, 1.1f, 3.0f}), &covered);
  EXPECT_EQ(a, 1.0);
  EXPECT_GT(covered, 20000u);
}

TEST_F(Peer, StanfordBunnyFullHd) {
  if (!std::filesystem::exists(VKSCAN_BUNNY)) {
    if (test::in_ci()) FAIL() << VKSCAN_BUNNY << " missing (package glmark2-data)";
    GTEST_SKIP() << VKSCAN_BUNNY << " missing (package glmark2-data)";
  }
  std::vector<MaterialDef> materials;
  Mesh bunny = load_obj(VKSCAN_BUNNY, materials, 0);
  // The peer culls by winding; vkscan culls a face only if all its vertex
  // normals face away (textbook 17.1). Compare like with like: face normals.
  bunny.normals.clear();
  Bounds b;
  for (auto& p : bunny.positions) b.add(p);
  FrameSettings s;
  s.width = 1920, s.height = 1080;
  s.camera = frame_bounds(b, 1920.0 / 1080.0);
  for (Cull cull : {Cull::back, Cull::none}) {
    s.cull = cull;
    size_t covered;
    double a = agreement(*gpu, {bunny}, s, &covered);
    EXPECT_GE(a, 0.9999) << "cull " << (cull == Cull::back ? "back" : "none");
    EXPECT_GT(covered, 200000u);
    std::printf("bunny 1920x1080 cull %s: %.6f%% of pixels agree\n", cull == Cull::back ? "back" : "none", a * 100.0);
  }
}

// The fractions of pixels within 1/255 and within 8/255 of each other.
std::pair<double, double> matching(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t within_1 = 0, within_8 = 0;
  for (size_t p = 0; p < a.size(); ++p) {
    int worst = 0;
    for (int k = 0; k < 24; k += 8) worst = std::max(worst, std::abs(int((a[p] >> k) & 255) - int((b[p] >> k) & 255)));
    within_1 += worst <= 1, within_8 += worst <= 8;
  }
  return {double(within_1) / double(a.size()), double(within_8) / double(a.size())};
}

// A scene file drawn by the compute path and by the benchmark's graphics
// baseline (`vkscan bench`), which draws the same shadow maps and textures
// with the graphics pipeline; `shadows` false: the compute path without them.
struct BaselineCase {
  Frame frame;
  std::vector<uint32_t> ours, theirs;
};
BaselineCase baseline_case(Gpu& gpu, const std::string& scene, int width, int height, bool shadows = true) {
  RenderOptions o;
  o.scene = std::string(VKSCAN_SCENES) + "/" + scene;
  o.width = width, o.height = height;
  const Scene sc = load_scene(o.scene);
  BaselineCase c;
  c.frame = build_frame(sc.meshes, frame_settings(o, sc));
  c.theirs = GraphicsBaseline(gpu, c.frame, sc.meshes).image();
  FrameSettings s = frame_settings(o, sc);
  s.shadows.enabled = shadows;
  c.ours = GpuRenderer(gpu).render(build_frame(sc.meshes, s)).rgba8;
  return c;
}

// Three lights cast shadows (directional, point: six maps, spot). The shadow
// test is the same arithmetic (shadow.h) on maps drawn from the same
// matrices; the two rasterizers' depths differ in their last bits, which the
// bias absorbs, so only a PCF sample on a shadow's very edge may flip.
TEST_F(Peer, TheBaselineDrawsTheSameShadows) {
  if (!std::filesystem::exists(VKSCAN_BUNNY)) GTEST_SKIP() << VKSCAN_BUNNY << " missing (package glmark2-data)";
  BaselineCase c = baseline_case(*gpu, "showcase.json", 320, 180);
  EXPECT_EQ(c.frame.shadow_maps.size(), 8u);
  EXPECT_GE(matching(c.ours, c.theirs).first, 0.999);
  // Without its shadows the compute path's picture is another one.
  EXPECT_LT(matching(baseline_case(*gpu, "showcase.json", 320, 180, false).ours, c.theirs).first, 0.95);
}

// A checker texture (trilinear) and a marble (procedural) under a spot
// light's shadow. The hardware takes a texture's level of detail from
// differences over 2 x 2 pixel quads, and the marble's filter width from
// fwidth, where the compute path takes the exact derivatives of its
// barycentrics (texture_sample.h): the checker's edges and the marble's veins
// blend their levels a little differently, a few 8-bit steps (at 1080p 0.7% of
// the pixels differ by more than 1/255; here, where the squares are smaller
// on screen, 3.5%; none by more than 8 but silhouette pixels).
TEST_F(Peer, TheBaselineDrawsTheSameTexturesWithinTheirFiltering) {
  if (!std::filesystem::exists(VKSCAN_BUNNY)) GTEST_SKIP() << VKSCAN_BUNNY << " missing (package glmark2-data)";
  BaselineCase c = baseline_case(*gpu, "bench/bunny_shadows_texture.json", 320, 180);
  EXPECT_EQ(map_features(c.frame) & (SHADE_FEATURE_TEXTURE | SHADE_FEATURE_PROCEDURAL),
            SHADE_FEATURE_TEXTURE | (1u << PROC_MARBLE) << SHADE_FEATURE_PROC_SHIFT);
  EXPECT_EQ(c.frame.shadow_maps.size(), 1u);
  auto [within_1, within_8] = matching(c.ours, c.theirs);
  EXPECT_GE(within_1, 0.95);
  EXPECT_GE(within_8, 0.9995);
}

}  // namespace
}  // namespace vks

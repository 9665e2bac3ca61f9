// The compute kernels against the CPU reference on the same frames: the ids
// must agree exactly, depth to 2 ulps (both evaluate the same float formula
// without fused operations, so they are expected to match bit for bit; the
// slack covers devices that round denormals differently) and the 8-bit image
// to 1/255 (pow() in the sRGB curve is not correctly rounded everywhere).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <tuple>

#include "reference/cpu_reference.h"
#include "app/render.h"
#include "shaders/shared/hemicube.h"
#include "vk/context.h"
#include "support.h"

namespace vks {
namespace {

struct Case {
  const char* name;
  std::vector<Mesh> meshes;
  FrameSettings settings;
};

int32_t ulps(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  return std::abs(ia - ib);
}

std::vector<Case> cases() {
  std::vector<Case> c;
  auto add = [&](const char* name, std::vector<Mesh> m, FrameSettings s) { c.push_back({name, std::move(m), s}); };
  add("soup perspective", {test::soup(3000, 1.5f, 1)}, test::settings(321, 203, {0.5f, 1, 4}, {0, 0, 0}, Cull::none));
  FrameSettings par = test::settings(256, 256, {2, 3, 6}, {0, 0, 0}, Cull::none);
  par.camera.projection = Projection::parallel;
  par.camera.window = {4.5f, 4.5f};
  add("soup parallel", {test::soup(3000, 1.5f, 2)}, par);
  add("closed sphere", {test::sphere(40, 60, 1.2f)}, test::settings(300, 200, {1, 1.5f, 3.5f}));
  add("sphere no culling", {test::sphere(24, 31, 1.2f)},
      test::settings(300, 200, {1, 1.5f, 3.5f}, {0, 0, 0}, Cull::none));
  add("grid", {test::grid(40, 1.0f)}, test::settings(257, 199, {0.2f, 0.3f, 2.2f}, {0, 0, 0}, Cull::none));
  add("fan", {test::polygon_fan(101, 1.0f)}, test::settings(200, 200, {0, 0, 2.5f}));
  add("slivers", {test::soup(2000, 1.5f, 3, 0.004f), test::soup(500, 1.5f, 4, 2.0f)},
      test::settings(300, 300, {0, 0, 4}, {0, 0, 0}, Cull::none));
  add("sub-pixel", {test::soup(20000, 1.5f, 5, 0.003f)}, test::settings(300, 300, {0, 0, 4}, {0, 0, 0}, Cull::none));
  add("larger than the screen", {test::soup(40, 1.0f, 6, 30.0f)},
      test::settings(160, 120, {0, 0, 3}, {0, 0, 0}, Cull::none));
  // Through the near plane and the eye, out of the sides, beyond the far plane.
  add("crossing every clip plane", {test::soup(400, 6.0f, 7, 8.0f), test::grid(8, 40.0f)},
      test::settings(240, 180, {0, 0, 2}, {0, 0, 0}, Cull::none));
  FrameSettings par_clip = test::settings(200, 150, {0, 0, 2}, {0, 0, 0}, Cull::none);
  par_clip.camera.projection = Projection::parallel;
  par_clip.camera.window = {3, 2.25f};
  add("parallel clipped", {test::soup(400, 6.0f, 8, 8.0f)}, par_clip);
  return c;
}

class GpuVsCpu : public test::GpuTest {};

// Each case through the tile path (the default for a frame without lines)
// and through the raster path (frames with lines, in bands, or whose tiles
// list too many triangles).
TEST_F(GpuVsCpu, SameIdsDepthAndImage) {
  GpuRenderer tiled(*gpu), raster(*gpu);
  raster.set_tile_path(false);
  for (const Case& c : cases()) {
    Frame f = build_frame(c.meshes, c.settings);
    EXPECT_FALSE(f.tiles.empty()) << c.name << ": a frame without lines takes the tile path";
    const FrameImages r = render_cpu(f);
    for (GpuRenderer* renderer : {&tiled, &raster}) {
      SCOPED_TRACE(std::string(c.name) + (renderer == &tiled ? ", tile path" : ", raster path"));
      FrameImages g = renderer->render(f);
      ASSERT_EQ(g.zbuf.size(), r.zbuf.size());
      size_t id_diff = 0, covered = 0;
      int32_t worst = 0;
      int worst_color = 0;
      for (size_t p = 0; p < r.zbuf.size(); ++p) {
        id_diff += key_id(g.zbuf[p]) != key_id(r.zbuf[p]);
        covered += key_id(r.zbuf[p]) != 0;
        worst = std::max(worst, ulps(key_depth(g.zbuf[p]), key_depth(r.zbuf[p])));
        for (int k = 0; k < 24; k += 8)
          worst_color = std::max(worst_color, std::abs(int((g.rgba8[p] >> k) & 255) - int((r.rgba8[p] >> k) & 255)));
      }
      EXPECT_EQ(id_diff, 0u);
      EXPECT_LE(worst, 2) << "depth ulps";
      EXPECT_LE(worst_color, 1);
      EXPECT_EQ(g.covered, covered) << "the shading pass's covered-pixel counter";
      EXPECT_GT(covered, 100u) << "the case must draw something";
    }
  }
}

// A frame whose lit triangles all have ks = 0 computes no highlight
// (lighting.h: lit_term's `specular`, a kernel constant); the default
// material, unused, has ks = 0.2 and must not count. Skipping C_s must change
// no pixel: the same frame computed with the highlight gives the same bits.
TEST_F(GpuVsCpu, NoHighlightComputedWhereNoLitMaterialHasOne) {
  FrameSettings s = test::settings(160, 120, {0.5f, 1, 4}, {0, 0, 0}, Cull::none);
  Material matte = FrameSettings::default_material();
  matte.ks = 0.0f;
  s.materials.push_back(matte);
  Mesh m = test::sphere(24, 31, 1.2f);
  m.material = 1;
  Frame f = build_frame({m}, s);
  EXPECT_FALSE(f.highlights);
  GpuRenderer renderer(*gpu);
  FrameImages without = renderer.render(f, true), cpu_without = render_cpu(f);
  f.highlights = true;
  FrameImages with = renderer.render(f, true), cpu_with = render_cpu(f);
  EXPECT_TRUE(without.rgba8 == with.rgba8);
  ASSERT_EQ(without.color.size(), with.color.size());
  EXPECT_EQ(std::memcmp(without.color.data(), with.color.data(), with.color.size() * sizeof(glm::vec4)), 0);
  EXPECT_TRUE(cpu_without.rgba8 == cpu_with.rgba8);
  m.material = 0;
  EXPECT_TRUE(build_frame({m}, s).highlights) << "the default material has ks = 0.2";
}

// The kernels load a frame's materials once where its triangles share one
// (SHADE_FEATURE_ONE_MATERIAL) or, where an invocation shades many tiles (a
// CPU device's passes), it has at most MATERIAL_CACHE_MAX (a pixel picks its
// triangle's from them); else each pixel loads its own. Every way, each
// triangle shows its own material, as the reference shows it.
TEST_F(GpuVsCpu, EachTriangleShowsItsOwnMaterialCachedOrNot) {
  GpuRenderer many_passes(*gpu), one_pass(*gpu);
  one_pass.set_shade_passes(1);
  for (uint n : {1u, 3u, MATERIAL_CACHE_MAX - 1, MATERIAL_CACHE_MAX + 4}) {
    FrameSettings s = test::settings(200, 150, {0.2f, 0.3f, 2.2f}, {0, 0, 0}, Cull::none);
    for (uint k = 0; k < n; ++k) {
      Material m = FrameSettings::default_material();
      m.odr = float(k + 1) / float(n), m.odg = 1.0f - m.odr, m.odb = float(k % 2), m.oe = float(2 + 3 * k);
      s.materials.push_back(m);
    }
    Mesh grid = test::grid(12, 1.0f);
    for (size_t t = 0; t < grid.triangles.size(); ++t) grid.tri_materials.push_back(1 + uint(t % n));
    Frame f = build_frame({grid}, s);
    EXPECT_EQ(f.shared_material, n == 1 ? 1u : kNoMaterial);
    const FrameImages r = render_cpu(f);
    std::set<uint32_t> colors(r.rgba8.begin(), r.rgba8.end());
    EXPECT_GT(colors.size(), n) << "each material shows";
    for (GpuRenderer* renderer : {&many_passes, &one_pass}) {
      SCOPED_TRACE(std::to_string(n) + " materials besides the default, " +
                   (renderer == &one_pass ? "one tile" : "many tiles") + " per invocation");
      FrameImages g = renderer->render(f);
      int worst = 0;
      for (size_t p = 0; p < r.rgba8.size(); ++p)
        for (int k = 0; k < 24; k += 8)
          worst = std::max(worst, std::abs(int((g.rgba8[p] >> k) & 255) - int((r.rgba8[p] >> k) & 255)));
      EXPECT_LE(worst, 1) << "8-bit channels";
    }
  }
}

// A dispatch of more groups than one grid dimension holds (65,535 on
// lavapipe) is spread over a 2D grid, and the kernel rebuilds its linear
// invocation index (LINEAR_INVOCATION). The hemicube sum runs one invocation
// per cell: a top face of 2100 x 2100 cells is 68,907 groups of 64. With one
// triangle filling every face and every cell's weight 1, the row counts
// each cell exactly once: none skipped, none run twice.
TEST_F(GpuVsCpu, DispatchBeyondOneGridDimensionRunsEveryInvocationOnce) {
  const int n = 2100;
  const uint64_t top_groups = (uint64_t(n) * n + HEMICUBE_GROUP_SIZE - 1) / HEMICUBE_GROUP_SIZE;
  ASSERT_GT(top_groups, uint64_t(gpu->context().props.limits.maxComputeWorkGroupCount[0]));
  Mesh quad;  // z = 0.5 in clip space, beyond every side plane: it covers the face
  quad.positions = {{-2, -2, 0.5f}, {2, -2, 0.5f}, {2, 2, 0.5f}, {-2, 2, 0.5f}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  std::vector<Frame> faces;
  for (int k = 0; k < 5; ++k)
    faces.push_back(build_depth_frame({quad}, {n, k == 0 ? n : n / 2, glm::dmat4(1.0), Cull::none}));
  const std::vector<uint64_t> weights(uint64_t(n) * n + uint64_t(n) * (n / 2), 1);
  GpuRenderer renderer(*gpu);
  const std::vector<uint64_t> row = renderer.hemicube(faces, {0, 0}, weights, 1);
  EXPECT_EQ(row[0], uint64_t(n) * n + 4 * uint64_t(n) * (n / 2));
}

// Large images through both paths, against the reference.
TEST_F(GpuVsCpu, LargeImageMatchesTheReference) {
  FrameSettings s = test::settings(3000, 1500, {0, 0, 3}, {0, 0, 0}, Cull::none);
  Frame f = build_frame({test::soup(200, 1.0f, 9, 1.5f)}, s);
  GpuRenderer raster(*gpu);
  raster.set_tile_path(false);
  FrameImages g = GpuRenderer(*gpu).render(f), gr = raster.render(f), r = render_cpu(f);
  EXPECT_TRUE(g.zbuf == r.zbuf && gr.zbuf == r.zbuf);
  EXPECT_EQ(g.rgba8.back(), r.rgba8.back());
  EXPECT_EQ(gr.rgba8.back(), r.rgba8.back());
}

// classify.comp lists the runs of pixels to shade and shade.comp walks the list
// in one indirect dispatch of at most RUN_LIST_MAX_GROUPS groups, each taking
// `passes` x RUNS_PER_PASS consecutive runs; a longer list is walked by each
// group again a dispatch further on. A grid covering every pixel lists one run
// per 8 pixels: more than one dispatch holds at 1 pass (2400 x 2400) and at 2
// (3000 x 2900, the jump to the next chunk after a group's passes; without the
// linear color, so that one band holds it); every pixel must still be shaded
// once and match the reference.
TEST_F(GpuVsCpu, RunListLongerThanOneDispatchIsWalkedWhole) {
  for (auto [passes, width, height] : {std::tuple{1u, 2400, 2400}, std::tuple{2u, 3000, 2900}}) {
    SCOPED_TRACE(std::to_string(passes) + " passes");
    FrameSettings s = test::settings(width, height, {0, 0, 1}, {0, 0, 0}, Cull::none);
    s.background = {1.0f, 0.0f, 1.0f};  // an unshaded pixel (left with the background) stands out
    Frame f = build_frame({test::grid(64, 4.0f)}, s);
    const uint64_t pixels = uint64_t(s.width) * s.height;
    ASSERT_GT(pixels / RUN_PIXELS, uint64_t(RUN_LIST_MAX_GROUPS) * RUNS_PER_PASS * passes)
        << "one dispatch would hold the list";
    GpuRenderer renderer(*gpu);
    renderer.set_shade_passes(passes);
    renderer.set_tile_path(false);                      // the run list is the raster path's
    auto prepared = renderer.prepare(f, false, false);  // the image only: one band of rows holds it
    renderer.run(*prepared);
    FrameImages g = renderer.read(*prepared), r = render_cpu(f);
    EXPECT_EQ(g.covered, pixels) << "the grid covers every pixel";
    int worst = 0;
    for (size_t p = 0; p < pixels; ++p)
      for (int k = 0; k < 24; k += 8)
        worst = std::max(worst, std::abs(int((g.rgba8[p] >> k) & 255) - int((r.rgba8[p] >> k) & 255)));
    EXPECT_LE(worst, 1);
    EXPECT_NE(g.rgba8.back(), pack_srgb8(tone_map(f.background, f.exposure, f.tonemap))) << "the last run was shaded";
  }
}

// Every scenes/ file in every shading mode: the same picture from both.
TEST_F(GpuVsCpu, EveryScenesFileInEveryShadingMode) {
  int scenes = 0;
  GpuRenderer renderer(*gpu);
  for (auto& entry : std::filesystem::directory_iterator(VKSCAN_SCENES)) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = load_scene(entry.path().string());
    ++scenes;
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      SCOPED_TRACE(entry.path().filename().string() + " mode " + std::to_string(int(mode)));
      FrameSettings s;
      s.width = scene.width / 2, s.height = scene.height / 2;  // half size keeps the suite quick
      s.camera = resolve_camera(scene.camera, {}, world_bounds(scene.meshes), double(s.width) / s.height);
      s.background = scene.background;
      s.shading = mode, s.force_shading = true;
      s.materials.clear();
      for (auto& d : scene.materials) s.materials.push_back(d.m);
      s.lights = scene.lights;
      s.textures = scene.textures;
      Frame f = build_frame(scene.meshes, s);
      FrameImages g = renderer.render(f), r = render_cpu(f);
      int worst = 0;
      size_t ids = 0;
      for (size_t p = 0; p < r.rgba8.size(); ++p) {
        ids += key_id(g.zbuf[p]) != key_id(r.zbuf[p]);
        for (int k = 0; k < 24; k += 8)
          worst = std::max(worst, std::abs(int((g.rgba8[p] >> k) & 255) - int((r.rgba8[p] >> k) & 255)));
      }
      EXPECT_EQ(ids, 0u);
      EXPECT_LE(worst, 1) << "8-bit channels";
    }
  }
  EXPECT_GE(scenes, 6);
}

}  // namespace
}  // namespace vks

// The tile path (shaders/shared/tiles.h) against the raster path on frames of
// large and of small triangles: the same kernels' shading from the same
// triangle at each pixel, so every output must agree bit for bit; and which
// frames take it.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <optional>

#include "reference/cpu_reference.h"
#include "app/render.h"
#include "support.h"
#include "frame/tiles.h"

namespace vks {
namespace {

class TilePath : public test::GpuTest {
 protected:
  // Renders f both ways (with AOVs, and the image alone) and compares.
  void expect_same_as_raster_path(const Frame& f) {
    ASSERT_FALSE(f.tiles.empty()) << "the frame must take the tile path";
    for (uint g = 0; g < TILE_GROUPS; ++g) tiles_in_group[g] += f.tiles_in_group[g];
    GpuRenderer tiled(*gpu), raster(*gpu);
    raster.set_tile_path(false);
    FrameImages t = tiled.render(f, true), r = raster.render(f, true), c = render_cpu(f);
    EXPECT_TRUE(t.zbuf == r.zbuf) << "ids and depth";
    EXPECT_TRUE(t.rgba8 == r.rgba8) << "the image";
    ASSERT_EQ(t.color.size(), r.color.size());
    EXPECT_EQ(std::memcmp(t.color.data(), r.color.data(), t.color.size() * sizeof(glm::vec4)), 0) << "linear color";
    ASSERT_EQ(t.aovs.size(), r.aovs.size());
    EXPECT_EQ(std::memcmp(t.aovs.data(), r.aovs.data(), t.aovs.size() * sizeof(AovTexel)), 0) << "normal, albedo";
    EXPECT_EQ(t.covered, r.covered);
    size_t ids = 0, covered = 0;
    for (size_t p = 0; p < c.zbuf.size(); ++p) {
      ids += key_id(t.zbuf[p]) != key_id(c.zbuf[p]);
      covered += key_id(c.zbuf[p]) != 0;
    }
    EXPECT_EQ(ids, 0u) << "against the CPU reference";
    EXPECT_EQ(t.covered, covered);
    EXPECT_GT(covered, 0u);
    // The image alone: the background from fills.
    auto prepared = tiled.prepare(f, false, false);
    tiled.run(*prepared);
    FrameImages alone = tiled.read(*prepared);
    EXPECT_TRUE(alone.rgba8 == t.rgba8);
    EXPECT_TRUE(alone.zbuf == t.zbuf);
    // Without the z-buffer (as `vkscan bench` runs it): the same image and
    // count, no z-buffer read back and 8 bytes less per pixel.
    auto no_zbuf = tiled.prepare(f, false, false, false);
    tiled.run(*no_zbuf);
    FrameImages image_only = tiled.read(*no_zbuf);
    EXPECT_TRUE(image_only.rgba8 == t.rgba8) << "the image without a z-buffer";
    EXPECT_EQ(image_only.covered, t.covered);
    EXPECT_TRUE(image_only.zbuf.empty());
    EXPECT_NEAR(tiled.bytes_per_pixel(*prepared) - tiled.bytes_per_pixel(*no_zbuf), 8.0, 0.01);
    // One tile per subgroup (as on a GPU) instead of a CPU device's several.
    GpuRenderer one_pass(*gpu);
    one_pass.set_shade_passes(1);
    FrameImages o = one_pass.render(f, true);
    EXPECT_TRUE(o.rgba8 == t.rgba8 && o.zbuf == t.zbuf && o.covered == t.covered) << "one tile per subgroup";
  }
  // Every group of tiles (tiles.h: tile_group), and so each of its kernels, was seen.
  void expect_every_group() {
    for (uint g = 0; g < TILE_GROUPS; ++g) EXPECT_GT(tiles_in_group[g], 0u) << "no tile of group " << g;
  }
  std::array<uint64_t, TILE_GROUPS> tiles_in_group{};
};

TEST_F(TilePath, SameAsRasterPathOnLargeTriangles) {
  // Shared edges and a shared centre (the fill rule between neighbours),
  // partial tiles (sizes not multiples of 8), triangles through the near
  // plane and far outside the screen (clipped pieces, deep overlap).
  SCOPED_TRACE("grid");
  expect_same_as_raster_path(
      build_frame({test::grid(3, 1.0f)}, test::settings(203, 117, {0.2f, 0.3f, 2.2f}, {0, 0, 0}, Cull::none)));
  SCOPED_TRACE("fan");
  expect_same_as_raster_path(build_frame({test::polygon_fan(12, 1.0f)}, test::settings(200, 201, {0, 0, 2.5f})));
  SCOPED_TRACE("crossing, and through the near plane");
  // Two triangles that pierce each other (depth decides along a line) and a
  // floor from behind the eye to far beyond the target (clipped into pieces).
  const Frame crossing = build_frame({test::single({{-3, -3, -1},
                                                    {3, -3, -1},
                                                    {0, 3, 1},
                                                    {-3, 3, -1},
                                                    {0, -3, 0},
                                                    {3, 3, 0.5f},
                                                    {-4, -1, -8},
                                                    {4, -1, -8},
                                                    {0, -1, 6}},
                                                   false)},
                                     test::settings(161, 120, {0, 0, 3}, {0, 0, 0}, Cull::none));
  EXPECT_GE(crossing.stats.clipped, 1u) << "a triangle crossed the near plane";
  expect_same_as_raster_path(crossing);
  FrameSettings par = test::settings(150, 100, {0, 0, 3}, {0, 0, 0}, Cull::none);
  par.camera.projection = Projection::parallel;
  par.camera.window = {3, 2};
  SCOPED_TRACE("parallel");
  expect_same_as_raster_path(build_frame({test::grid(2, 1.0f)}, par));
  expect_every_group();
}

// Small triangles, the frames that used to take the raster path alone: a
// closed sphere with and without back-face culling (depth decides between
// its halves), soups of small and of sub-pixel triangles (many cover no
// pixel centre; deep overlap) and the lists the host builds for them three
// ways (pixel scan, box, spans: host/frame/tiles.cpp), a parallel camera.
TEST_F(TilePath, SameAsRasterPathOnSmallTriangles) {
  SCOPED_TRACE("sphere");
  expect_same_as_raster_path(build_frame({test::sphere(40, 60, 1.2f)}, test::settings(301, 203, {1, 1.5f, 3.5f})));
  SCOPED_TRACE("sphere, no culling");
  expect_same_as_raster_path(
      build_frame({test::sphere(30, 40, 1.2f)}, test::settings(160, 120, {1, 1.5f, 3.5f}, {0, 0, 0}, Cull::none)));
  for (float size : {0.3f, 0.05f, 0.01f}) {
    SCOPED_TRACE("soup of size " + std::to_string(size));
    expect_same_as_raster_path(
        build_frame({test::soup(3000, 1.5f, 7u, size)}, test::settings(203, 157, {0, 0, 3}, {0, 0, 0}, Cull::none)));
  }
  FrameSettings par = test::settings(150, 100, {0, 0, 3}, {0, 0, 0}, Cull::none);
  par.camera.projection = Projection::parallel;
  par.camera.window = {3, 2};
  SCOPED_TRACE("parallel");
  expect_same_as_raster_path(build_frame({test::sphere(20, 30, 1.0f)}, par));
  expect_every_group();
}

// The scene files (the Cornell box; textures, bump and procedural maps,
// shadows where they have them), each in its own shading and the Cornell box
// in every mode. Each frame compiles its own kernels three times (most of
// this test's time), so the modes are not repeated for every file.
TEST_F(TilePath, SameAsRasterPathOnTheSceneFiles) {
  int tiled = 0, maps = 0, shadows = 0;
  for (auto& entry : std::filesystem::directory_iterator(VKSCAN_SCENES)) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = load_scene(entry.path().string());
    std::vector<std::optional<Shading>> modes = {std::nullopt};  // the scene's own
    if (entry.path().filename() == "cornell.json") modes = {Shading::flat, Shading::gouraud, Shading::phong};
    for (std::optional<Shading> mode : modes) {
      SCOPED_TRACE(entry.path().filename().string() + " mode " + (mode ? std::to_string(int(*mode)) : "own"));
      RenderOptions o;
      o.scene = entry.path().string();
      o.width = 160, o.height = 120;  // every feature of the scene, at a size this suite can afford
      FrameSettings s = frame_settings(o, scene);
      if (mode) s.shading = *mode, s.force_shading = true;
      Frame f = build_frame(scene.meshes, s);
      if (f.tiles.empty()) continue;  // lines (wireframe.json)
      expect_same_as_raster_path(f);
      ++tiled;
      maps += map_features(f) != 0;
      shadows += !f.shadow_maps.empty();
    }
  }
  EXPECT_GE(tiled, 9) << "frames that took the tile path";
  EXPECT_GE(maps, 3) << "with texture, bump or procedural maps";
  EXPECT_GE(shadows, 3) << "with shadow maps";
  expect_every_group();
}

TEST(TileChoice, LinesOrLongListsTakeTheRasterPath) {
  Frame f = build_frame({test::sphere(40, 60, 1.2f)}, test::settings(300, 200, {1, 1.5f, 3.5f}));
  ASSERT_FALSE(f.tiles.empty()) << "small triangles take the tile path";
  const uint32_t shaded = tiles_with_triangles(f), entries = uint32_t(f.tile_tris.size());
  EXPECT_GT(entries, 2 * shaded) << "a sphere's tiles list several triangles";
  EXPECT_TRUE(tile_frame(f, (entries + shaded - 1) / shaded)) << "a mean list of at most the limit";
  EXPECT_EQ(f.tile_tris.size(), entries);
  EXPECT_FALSE(tile_frame(f, entries / shaded - 1)) << "a longer mean list";
  EXPECT_TRUE(f.tiles.empty() && f.tile_tris.empty());
  EXPECT_EQ(tiles_with_triangles(f), 0u);
  FrameSettings s = test::settings(200, 200, {0, 0, 2.5f});
  EXPECT_FALSE(build_frame({test::polygon_fan(12, 1.0f)}, s).tiles.empty());
  s.wireframe = Wireframe::overlay;
  EXPECT_TRUE(build_frame({test::polygon_fan(12, 1.0f)}, s).tiles.empty()) << "lines need the z-buffer first";
}

}  // namespace
}  // namespace vks

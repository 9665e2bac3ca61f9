// The tile path (shaders/shared/tiles.h) against the raster path on frames of
// large triangles: the same kernels' shading from the same triangle at each
// pixel, so every output must agree bit for bit; and which frames take it.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>

#include "cpu_reference.h"
#include "render.h"
#include "support.h"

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
    // The image alone (as `vkscan bench` runs it): the background from fills.
    auto prepared = tiled.prepare(f, false, false);
    tiled.run(*prepared);
    FrameImages alone = tiled.read(*prepared);
    EXPECT_TRUE(alone.rgba8 == t.rgba8);
    EXPECT_TRUE(alone.zbuf == t.zbuf);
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
  expect_same_as_raster_path(build_frame({test::grid(3, 1.0f)}, test::settings(203, 117, {0.2f, 0.3f, 2.2f}, {0, 0, 0}, Cull::none)));
  SCOPED_TRACE("fan");
  expect_same_as_raster_path(build_frame({test::polygon_fan(12, 1.0f)}, test::settings(200, 201, {0, 0, 2.5f})));
  SCOPED_TRACE("crossing, and through the near plane");
  // Two triangles that pierce each other (depth decides along a line) and a
  // floor from behind the eye to far beyond the target (clipped into pieces).
  const Frame crossing = build_frame({test::single({{-3, -3, -1}, {3, -3, -1}, {0, 3, 1}, {-3, 3, -1}, {0, -3, 0},
                                                    {3, 3, 0.5f}, {-4, -1, -8}, {4, -1, -8}, {0, -1, 6}},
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

// The scene files whose triangles are all large (the Cornell box; textures,
// bump and procedural maps, shadows where they have them), in every shading mode.
TEST_F(TilePath, SameAsRasterPathOnTheSceneFiles) {
  int tiled = 0, maps = 0, shadows = 0;
  for (auto& entry : std::filesystem::directory_iterator(VKSCAN_SCENES)) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = load_scene(entry.path().string());
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      SCOPED_TRACE(entry.path().filename().string() + " mode " + std::to_string(int(mode)));
      RenderOptions o;
      o.scene = entry.path().string();
      FrameSettings s = frame_settings(o, scene);
      s.shading = mode, s.force_shading = true;
      // The whole scene, and its meshes of few triangles alone (floors, walls,
      // boxes: textured, bumped, procedural, shadowed ones among them).
      std::vector<Mesh> few;
      for (const Mesh& m : scene.meshes)
        if (m.triangles.size() <= 64) few.push_back(m);
      for (const auto& meshes : {scene.meshes, few}) {
        if (meshes.empty()) continue;
        Frame f = build_frame(meshes, s);
        if (f.tiles.empty()) continue;
        expect_same_as_raster_path(f);
        ++tiled;
        maps += map_features(f) != 0;
        shadows += !f.shadow_maps.empty();
      }
    }
  }
  EXPECT_GE(tiled, 9) << "frames that took the tile path";
  EXPECT_GE(maps, 3) << "with texture, bump or procedural maps";
  EXPECT_GE(shadows, 3) << "with shadow maps";
  expect_every_group();
}

TEST(TileChoice, SmallTrianglesOrLinesTakeTheRasterPath) {
  EXPECT_TRUE(build_frame({test::sphere(40, 60, 1.2f)}, test::settings(300, 200, {1, 1.5f, 3.5f})).tiles.empty());
  FrameSettings s = test::settings(200, 200, {0, 0, 2.5f});
  EXPECT_FALSE(build_frame({test::polygon_fan(12, 1.0f)}, s).tiles.empty());
  s.wireframe = Wireframe::overlay;
  EXPECT_TRUE(build_frame({test::polygon_fan(12, 1.0f)}, s).tiles.empty()) << "lines need the z-buffer first";
}

}  // namespace
}  // namespace vks

// Frames beyond one storage-buffer binding are rendered in bands of rows and
// chunks of triangles (host/frame/bands.h), an execution detail: with the binding
// limit lowered, every output must equal the one-pass render bit for bit; and a
// 16384 x 16384 image (a 2 GiB z-buffer, 16 x lavapipe's 128 MiB binding)
// renders with the CPU reference's z-buffer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "frame/plan.h"
#include "frame/bands.h"
#include "reference/cpu_reference.h"
#include "support.h"

namespace vks {
namespace {

Frame busy_frame(int w, int h, Wireframe wire, Shading shading = Shading::phong) {
  FrameSettings s = test::settings(w, h, {2.5f, 3.0f, 5.0f});
  s.shading = shading, s.force_shading = true;
  s.lights[1].shadow_maps = 1;  // the directional light casts shadows
  s.wireframe = wire;
  Mesh ground = test::grid(6, 3);
  for (auto& p : ground.positions) p = glm::vec3(p.x, -1.0f, p.y);
  for (auto& t : ground.triangles) std::swap(t.y, t.z);  // facing up
  return build_frame({test::sphere(20, 40, 1.0f), ground}, s);
}

// One plan per frame decides the path, the bands and the chunks; each
// backend reads it.
TEST(Bands, ThePlanTakesTheTilePathOnlyInOneBandAndOneBinding) {
  const Frame f = busy_frame(203, 157, Wireframe::off);
  ASSERT_FALSE(f.tiles.empty()) << "a frame without lines has tile lists";
  const FramePlan tiles = plan_frame(f, {});
  EXPECT_TRUE(tiles.tiled());
  EXPECT_EQ(tiles.bands.size(), 1u);
  EXPECT_EQ(tiles.bands[0].rows, 157);
  EXPECT_TRUE(tiles.chunks.empty() && tiles.jobs.empty()) << "the tile path has no raster jobs";

  std::vector<RasterJob> want;
  make_raster_jobs(f, want);
  const FramePlan raster = plan_frame(f, {.tile_path = false});
  EXPECT_FALSE(raster.tiled());
  EXPECT_TRUE(std::equal(raster.jobs.begin(), raster.jobs.end(), want.begin(), want.end(),
                         [](const RasterJob& a, const RasterJob& b) { return std::memcmp(&a, &b, sizeof a) == 0; }))
      << "the jobs made for a frame that has tile lists";
  EXPECT_EQ(reference_plan(f).path, RenderPath::raster) << "the CPU reference rasterizes";

  const FramePlan banded = plan_frame(f, {.band_pixels = 203 * 40});
  EXPECT_FALSE(banded.tiled()) << "several bands take the raster path";
  ASSERT_EQ(banded.bands.size(), 4u);
  EXPECT_EQ(banded.bands[3].row0, 120);
  EXPECT_EQ(banded.bands[3].rows, 37);

  const FramePlan chunked = plan_frame(f, {.binding = 16384});
  EXPECT_FALSE(chunked.tiled()) << "triangle buffers beyond one binding take the raster path";
  EXPECT_GT(chunked.chunks.size(), 3u);
  EXPECT_EQ(chunked.band_rows, 16384 / (203 * 8)) << "the z-buffer's rows that one binding holds";

  const Frame lines = busy_frame(203, 157, Wireframe::overlay);
  ASSERT_TRUE(lines.tiles.empty()) << "lines need the z-buffer first";
  const FramePlan wire = plan_frame(lines, {});
  EXPECT_FALSE(wire.tiled());
  EXPECT_EQ(wire.jobs.data(), lines.jobs.data()) << "the frame's own jobs, not a copy";
}

TEST(Bands, EveryJobRowLandsInExactlyOneBandAndChunk) {
  const Frame f = busy_frame(203, 157, Wireframe::off);
  const FramePlan plan = reference_plan(f);
  const std::span<const RasterJob> frame_jobs = plan.jobs;
  ASSERT_FALSE(frame_jobs.empty()) << "a frame on the tile path: its jobs made for the raster path";
  for (int rows : {1, 7, 23, 156, 157}) {
    const std::vector<Band> bands = split_into_bands(frame_jobs, f.height, rows);
    ASSERT_EQ(bands.size(), size_t((157 + rows - 1) / rows)) << rows;
    std::vector<int> per_row(157, 0), want(157, 0);
    for (const RasterJob& j : frame_jobs)
      for (int y = j.row_begin; y <= j.row_end; ++y) ++want[y];
    for (const Band& b : bands)
      for (const RasterJob& j : b.jobs) {
        EXPECT_GE(j.row_begin, b.row0);
        EXPECT_LT(j.row_end, b.row0 + b.rows);
        for (int y = j.row_begin; y <= j.row_end; ++y) ++per_row[y];
      }
    EXPECT_EQ(per_row, want) << rows << " rows per band";
  }
  // Chunks: consecutive, every raster record and job in its chunk's windows.
  EXPECT_TRUE(split_into_chunks(f, frame_jobs, 1 << 30).empty()) << "everything fits one binding";
  const std::vector<Chunk> chunks = split_into_chunks(f, frame_jobs, 16384);
  ASSERT_GT(chunks.size(), 3u);
  uint32_t next = 0;
  size_t jobs = 0;
  for (const Chunk& c : chunks) {
    EXPECT_EQ(c.first, next);
    EXPECT_EQ(c.first % 64, 0u);
    EXPECT_EQ(c.tri_base % 64, 0u);
    EXPECT_EQ(c.vertex_base % 64, 0u);
    EXPECT_LE((c.end - c.first) * sizeof(TriShade), 16384u);
    EXPECT_LE((c.tri_end - c.tri_base) * sizeof(RasterTri), 16384u);
    EXPECT_LE((c.vertex_end - c.vertex_base) * sizeof(Vertex), 16384u);
    for (uint32_t t = c.first; t < c.end; ++t)
      for (uint32_t v : {f.shade[t].v0, f.shade[t].v1, f.shade[t].v2}) {
        EXPECT_GE(v, c.vertex_base);
        EXPECT_LT(v, c.vertex_end);
      }
    for (const RasterJob& j : c.jobs) {
      ASSERT_LT(c.tri_base + j.tri, c.tri_end);
      const uint32_t id = f.tris[c.tri_base + j.tri].id;
      EXPECT_TRUE(id > c.first && id <= c.end) << "a job of another chunk's triangle";
    }
    jobs += c.jobs.size();
    next = c.end;
  }
  EXPECT_EQ(next, f.shade.size());
  EXPECT_EQ(jobs, frame_jobs.size()) << "every job in exactly one chunk";
  EXPECT_THROW(split_into_chunks(f, frame_jobs, 64 * sizeof(TriShade) - 1), std::runtime_error)
      << "not 64 triangles fit";
  EXPECT_EQ(band_rows(100, 50, 8, 1 << 20), 50) << "fits: one band";
  EXPECT_EQ(band_rows(100, 50, 8, 8 * 100 * 7 + 5), 7);
  EXPECT_THROW(band_rows(100, 50, 24, 2000), std::runtime_error) << "not one row fits";
}

class BandsGpu : public test::GpuTest {};

void expect_same(const FrameImages& a, const FrameImages& b, const char* what) {
  EXPECT_TRUE(a.zbuf == b.zbuf) << what;
  EXPECT_TRUE(a.rgba8 == b.rgba8) << what;
  EXPECT_TRUE(a.lines == b.lines) << what;
  EXPECT_EQ(a.covered, b.covered) << what;
  ASSERT_EQ(a.color.size(), b.color.size());
  if (!a.color.empty()) {
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4)), 0) << what;
  }
  ASSERT_EQ(a.aovs.size(), b.aovs.size());
  if (!a.aovs.empty()) {
    EXPECT_EQ(std::memcmp(a.aovs.data(), b.aovs.data(), a.aovs.size() * sizeof(AovTexel)), 0) << what;
  }
}

TEST_F(BandsGpu, BandsAndChunksGiveTheOnePassImageBitForBit) {
  for (auto [wire, shading] :
       {std::pair{Wireframe::off, Shading::phong}, std::pair{Wireframe::overlay, Shading::gouraud},
        std::pair{Wireframe::hidden, Shading::flat}}) {
    const Frame f = busy_frame(203, 157, wire, shading);
    GpuRenderer r(*gpu);
    const FrameImages whole = r.render(f, true);
    EXPECT_GT(whole.covered, 203u * 157u / 4);
    r.set_band_limit(203 * sizeof(AovTexel) * 23);  // 23 rows: 7 bands, the last of 19
    expect_same(r.render(f, true), whole, "23-row bands with AOVs");
    // 16 KiB: 5-row bands (without AOVs the color is widest) and chunks of 256 triangles.
    r.set_band_limit(16384);
    const FrameImages small = r.render(f, false);
    r.set_band_limit(UINT64_MAX);
    expect_same(small, r.render(f, false), "5-row bands, 256-triangle chunks");
  }
}

TEST_F(BandsGpu, A16384SquareImageRendersInBands) {
  if (gpu->max_image_dimension() < 16384) GTEST_SKIP() << "the device's images stop below 16384";
  FrameSettings s = test::settings(16384, 16384, {0.4f, 0.7f, 3.0f});
  const Frame f = build_frame({test::sphere(12, 24, 1.0f)}, s);
  GpuRenderer r(*gpu);
  auto p = r.prepare(f, false, false);  // no linear color: 2 GiB z-buffer + 1 GiB image on the host
  r.run(*p);
  const FrameImages g = r.read(*p);
  const std::vector<uint64_t> cpu = rasterize(f);
  ASSERT_EQ(g.zbuf.size(), cpu.size());
  EXPECT_TRUE(g.zbuf == cpu) << "the GPU's z-buffer, band by band, against the CPU reference's";
  uint64_t covered = 0;
  for (uint64_t k : cpu) covered += k != 0;
  EXPECT_EQ(g.covered, covered);
  EXPECT_GT(covered, uint64_t(16384) * 16384 / 10);
  EXPECT_NE(g.rgba8[size_t(8192) * 16384 + 8192], g.rgba8[0])
      << "the sphere's centre is shaded, the corner is background";
}

TEST_F(BandsGpu, TenMillionTrianglesRenderInChunks) {
  // 2 x 2,237^2 = 10,008,338 triangles: 560 MB of shading records, four times
  // lavapipe's binding; the z-buffer must equal the CPU reference's.
  if (gpu->max_storage_buffer_range() >= (uint64_t(1) << 30)) GTEST_SKIP() << "the device binds 1 GiB: no chunks";
  FrameSettings s = test::settings(320, 240, {0.3f, 0.2f, 2.4f});
  const Frame f = build_frame({test::grid(2237, 1.0f)}, s);
  ASSERT_EQ(f.shade.size(), 10008338u);
  GpuRenderer r(*gpu);
  auto p = r.prepare(f, false, false);
  r.run(*p);
  const FrameImages g = r.read(*p);
  const std::vector<uint64_t> cpu = rasterize(f);
  EXPECT_TRUE(g.zbuf == cpu) << "the GPU's z-buffer, chunk by chunk, against the CPU reference's";
  uint64_t covered = 0;
  for (uint64_t k : cpu) covered += k != 0;
  EXPECT_EQ(g.covered, covered) << "every covered pixel shaded by exactly one chunk";
  EXPECT_GT(covered, uint64_t(320) * 240 / 2);
}

}  // namespace
}  // namespace vks

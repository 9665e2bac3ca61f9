// Coverage rules of the shared rasterizer (CPU side; the GPU is held to the
// same results in test_gpu.cpp): spans equal a per-pixel edge-function test
// with the top-left rule, shared edges are owned by exactly one triangle,
// closed meshes have no holes and no double hits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "reference/cpu_reference.h"
#include "frame/setup.h"
#include "support.h"
#include "frame/tiles.h"

namespace vks {
namespace {

// An independent per-pixel inside test: three integer edge functions at the
// pixel centre, a pixel on an edge belongs to the triangle only for top or
// left edges (y down; the triangle in canonical orientation).
bool inside_brute(const RasterTri& t, int x, int y) {
  const int64_t px = int64_t(x) * 256 + 128, py = int64_t(y) * 256 + 128;
  const int64_t vx[3] = {t.x0, t.x1, t.x2}, vy[3] = {t.y0, t.y1, t.y2};
  for (int i = 0; i < 3; ++i) {
    int64_t ax = vx[i], ay = vy[i], bx = vx[(i + 1) % 3], by = vy[(i + 1) % 3];
    int64_t e = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    bool top = by == ay && bx > ax, left = by < ay;
    if (e < 0 || (e == 0 && !top && !left)) return false;
  }
  return true;
}

RasterTri random_tri(std::mt19937& rng, int scale) {
  std::uniform_int_distribution<int> c(-scale, 40 * 256 + scale), small(-scale, scale);
  RasterTri t{};
  int cx = c(rng), cy = c(rng);
  t.x0 = cx + small(rng), t.y0 = cy + small(rng);
  t.x1 = cx + small(rng), t.y1 = cy + small(rng);
  t.x2 = cx + small(rng), t.y2 = cy + small(rng);
  int64_t area = int64_t(t.x1 - t.x0) * (t.y2 - t.y0) - int64_t(t.y1 - t.y0) * (t.x2 - t.x0);
  if (area < 0) std::swap(t.x1, t.x2), std::swap(t.y1, t.y2);
  t.id = 1;
  return t;
}

TEST(Span, EqualsPerPixelEdgeTest) {
  std::mt19937 rng(7);
  int checked = 0;
  for (int scale : {40, 300, 2000, 12000}) {  // sub-pixel to larger than the 40x40 image
    for (int n = 0; n < 3000; ++n) {
      RasterTri t = random_tri(rng, scale);
      std::vector<RasterJob> jobs;
      make_jobs(t, 0, 40, 40, jobs);
      std::vector<int> hits(40 * 40, 0);
      for (auto& j : jobs)
        for (int y = j.row_begin; y <= j.row_end; ++y) {
          int xl, xr;
          triangle_span(t, y, j.col_begin, j.col_end, xl, xr);
          for (int x = xl; x <= xr; ++x) hits[y * 40 + x]++;
        }
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
          ASSERT_EQ(hits[y * 40 + x], inside_brute(t, x, y) ? 1 : 0)
              << "pixel " << x << "," << y << " triangle (" << t.x0 << "," << t.y0 << ") (" << t.x1 << "," << t.y1
              << ") (" << t.x2 << "," << t.y2 << ")";
          checked += hits[y * 40 + x];
        }
    }
  }
  EXPECT_GT(checked, 100000);
}

// The tile path's per-pixel test (tiles.h) against the same independent test,
// and the tiles' lists: a pixel a triangle covers lies in a tile that lists it;
// every tile is there once, its group's (tile_group) where the frame says.
TEST(Span, TilePathCoverageAndListsMissNothing) {
  std::mt19937 rng(11);
  int checked = 0;
  std::array<uint32_t, TILE_GROUPS> groups_seen{};
  for (int scale : {40, 300, 2000, 12000}) {
    Frame f;
    f.width = 43, f.height = 37;  // partial tiles at the right and bottom
    for (int n = 0; n < 200; ++n) f.tris.push_back(random_tri(rng, scale));
    tile_frame(f);
    ASSERT_EQ(f.tiles.size(), size_t((43 + 7) / 8) * ((37 + 7) / 8)) << "every tile once";
    std::vector<std::vector<uint32_t>> listed(f.tiles.size());
    std::vector<int> seen(f.tiles.size(), 0);
    std::array<uint32_t, TILE_GROUPS> in_group{};
    for (size_t k = 0; k < f.tiles.size(); ++k) {
      const TileEntry& e = f.tiles[k];
      const uint g = tile_group(e.end - e.first);
      EXPECT_EQ(e.first == e.end, k >= tiles_with_triangles(f)) << "the tiles with triangles come first";
      EXPECT_GE(k, first_tile_of_group(f, g)) << "tile " << k << " of group " << g;
      EXPECT_LT(k, first_tile_of_group(f, g) + f.tiles_in_group[g]) << "tile " << k << " of group " << g;
      ++in_group[g];
      const size_t at = (e.y0 / TILE_ROWS) * 6 + e.x0 / TILE_WIDTH;
      ++seen[at];
      listed[at].assign(f.tile_tris.begin() + e.first, f.tile_tris.begin() + e.end);
    }
    EXPECT_EQ(in_group, f.tiles_in_group);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), ptrdiff_t(seen.size())) << "every tile once";
    for (uint g = 0; g < TILE_GROUPS; ++g) groups_seen[g] += f.tiles_in_group[g];
    for (uint32_t i = 0; i < f.tris.size(); ++i)
      for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
          const bool inside = inside_brute(f.tris[i], x, y);
          ASSERT_EQ(covers_pixel(f.tris[i], x, y), inside) << "pixel " << x << "," << y;
          if (!inside) continue;
          const auto& l = listed[(y / TILE_ROWS) * 6 + x / TILE_WIDTH];
          ASSERT_TRUE(std::binary_search(l.begin(), l.end(), i)) << "triangle " << i << " at " << x << "," << y;
          ++checked;
        }
  }
  EXPECT_GT(checked, 10000);
  for (uint g = 0; g < TILE_GROUPS; ++g) EXPECT_GT(groups_seen[g], 0u) << "no tile of group " << g;
}

// The division behind every span end, against exact integer division: random
// operands as large as the guard band allows (|n| < 2^62, d up to 2^40) and
// quotients just below, at and above an integer, inside and around [lo, hi].
TEST(Span, ClampedFloorDivisionIsExact) {
  std::mt19937_64 rng(11);
  auto exact = [](int64_t n, int64_t d, int lo, int hi) {
    int64_t q = n >= 0 ? n / d : -((-n + d - 1) / d);
    return int(std::clamp<int64_t>(q, lo, hi));
  };
  int near_ends = 0;
  for (int i = 0; i < 400000; ++i) {
    const int64_t d = 256 * int64_t(1 + rng() % (int64_t(1) << (i % 33)));
    const int lo = int(rng() % 40000) - 20000, hi = lo + int(rng() % 20000);
    const int64_t end = i % 3 == 0 ? lo : hi, q = i % 3 == 2 ? int64_t(lo) - 3 + int64_t(rng() % uint64_t(hi - lo + 7))
                                                             : end - 1 + int64_t(rng() % 3);  // at, or around, [lo, hi]
    const int64_t r = std::array<int64_t, 5>{-1, 0, 1, d - 1, int64_t(rng() % uint64_t(d))}[i % 5];
    const int64_t n = i % 7 == 6 ? int64_t(rng() >> 2) - (int64_t(1) << 61) : q * d + r;  // or anywhere
    ASSERT_EQ(clamped_floor_div(n, d, lo, hi), exact(n, d, lo, hi))
        << n << " / " << d << " in [" << lo << ", " << hi << "]";
    near_ends += q == lo || q == hi;
  }
  EXPECT_GT(near_ends, 80000);
}

TEST(Span, SliversAndZeroArea) {
  // A sliver one subpixel wide crossing pixel centres, and collinear vertices.
  RasterTri sliver{256 * 2 + 128, 0, 256 * 2 + 129, 256 * 30, 256 * 2 + 128, 256 * 30, 0, 0, 0, 1};
  for (int y = 0; y < 30; ++y) {
    int xl, xr;
    triangle_span(sliver, y, 0, 39, xl, xr);
    for (int x = 0; x < 40; ++x) EXPECT_EQ(x >= xl && x <= xr, inside_brute(sliver, x, y));
  }
  glm::dvec4 line[3] = {{-0.5, -0.5, 0.5, 1}, {0, 0, 0.5, 1}, {0.5, 0.5, 0.5, 1}};
  RasterTri t;
  EXPECT_FALSE(setup_triangle(line, 1, 40, 40, t)) << "zero-area triangles cover nothing";
}

TEST(Span, TopLeftRuleOnPixelCentres) {
  // A square whose corners sit on pixel centres (2.5, 2.5) .. (6.5, 6.5), split
  // along its diagonal: the top and left edges are in, the right and bottom
  // out, the diagonal belongs to exactly one half: 4 x 4 pixels, each once.
  auto at = [](int c) { return c * 256 + 128; };
  RasterTri a{at(2), at(2), at(6), at(2), at(6), at(6), 0, 0, 0, 1};
  RasterTri b{at(2), at(2), at(6), at(6), at(2), at(6), 0, 0, 0, 2};
  int count[10][10] = {};
  for (const RasterTri& t : {a, b})
    for (int y = 0; y < 10; ++y) {
      int xl, xr;
      triangle_span(t, y, 0, 9, xl, xr);
      for (int x = xl; x <= xr; ++x) count[y][x]++;
    }
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x)
      EXPECT_EQ(count[y][x], (x >= 2 && x <= 5 && y >= 2 && y <= 5) ? 1 : 0) << x << "," << y;
}

// Every pixel's number of covering triangles.
std::vector<uint32_t> counts(const std::vector<Mesh>& meshes, const FrameSettings& s) {
  return coverage_count(build_frame(meshes, s));
}

TEST(Coverage, GridAndFanSharedEdgesOwnedOnce) {
  for (const Mesh& m : {test::grid(13, 1.0f), test::polygon_fan(37, 1.0f)}) {
    FrameSettings s = test::settings(97, 89, {0.3f, 0.2f, 2.7f}, {0, 0, 0}, Cull::none);
    auto c = counts({m}, s);
    // The union is convex: every pixel strictly between covered pixels of a row is covered.
    uint64_t covered = 0;
    for (int y = 0; y < s.height; ++y) {
      int first = -1, last = -1;
      for (int x = 0; x < s.width; ++x) {
        ASSERT_LE(c[y * s.width + x], 1u) << "pixel " << x << "," << y << " drawn twice";
        if (c[y * s.width + x]) last = x, first = first < 0 ? x : first;
      }
      for (int x = first; first >= 0 && x <= last; ++x)
        ASSERT_EQ(c[y * s.width + x], 1u) << "hole at " << x << "," << y;
      covered += first >= 0 ? last - first + 1 : 0;
    }
    EXPECT_GT(covered, 2000u);
  }
}

TEST(Coverage, ClosedMeshNoHolesNoDoubleHits) {
  // With culling off, every pixel of a closed convex mesh's silhouette is
  // covered exactly twice (front and back), and with back-face culling exactly
  // once, at the same pixels.
  Mesh ball = test::sphere(17, 23, 1.0f);
  for (glm::vec3 eye : {glm::vec3(0.4f, 0.9f, 3.1f), glm::vec3(-2.0f, -1.5f, 1.2f)}) {
    FrameSettings s = test::settings(120, 90, eye, {0, 0, 0}, Cull::none);
    auto both = counts({ball}, s);
    s.cull = Cull::back;
    auto front = counts({ball}, s);
    uint64_t inside = 0;
    for (size_t p = 0; p < both.size(); ++p) {
      ASSERT_TRUE(both[p] == 0 || both[p] == 2) << "pixel " << p << ": " << both[p];
      ASSERT_EQ(front[p] * 2, both[p]) << "pixel " << p;
      inside += front[p];
    }
    EXPECT_GT(inside, 3000u);
  }
}

}  // namespace
}  // namespace vks

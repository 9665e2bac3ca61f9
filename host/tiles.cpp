#include "tiles.h"

#include <algorithm>
#include <array>

#include "parallel.h"
#include "setup.h"

namespace vks {

bool all_triangles_large(const Frame& f) {
  return std::all_of(f.tris.begin(), f.tris.end(), [&](const RasterTri& t) {
    const PixelBox b = pixel_box(t, f.width, f.height);
    return b.c0 <= b.c1 && b.r0 <= b.r1 && int64_t(b.c1 - b.c0 + 1) * (b.r1 - b.r0 + 1) >= TILE_LARGE_PIXELS;
  });
}

void tile_frame(Frame& f) {
  const int tiles_x = (f.width + int(TILE_WIDTH) - 1) / int(TILE_WIDTH);
  const int tiles_y = (f.height + int(TILE_ROWS) - 1) / int(TILE_ROWS);
  std::vector<PixelBox> boxes(f.tris.size());
  for (size_t i = 0; i < f.tris.size(); ++i) boxes[i] = pixel_box(f.tris[i], f.width, f.height);
  // Each row of tiles on its own: a triangle is listed in the tiles from the
  // leftmost to the rightmost pixel of its spans in the row's pixel rows (the
  // spans are exact, the tiles between them conservative).
  struct Row {
    std::vector<uint32_t> count;  // per tile
    std::vector<uint32_t> tris;   // the tiles' lists, one after the other
    std::array<uint32_t, TILE_GROUPS> in_group{};  // tiles per group (tile_group)
  };
  std::vector<Row> rows(static_cast<size_t>(tiles_y));
  parallel_for(size_t(tiles_y), [&](size_t ty) {
    const int y0 = int(ty) * int(TILE_ROWS), y1 = std::min(y0 + int(TILE_ROWS), f.height) - 1;
    Row& row = rows[ty];
    row.count.assign(size_t(tiles_x) + 1, 0);
    std::vector<std::array<uint32_t, 3>> ranges;  // triangle, first tile, last tile
    for (size_t i = 0; i < f.tris.size(); ++i) {
      const PixelBox& b = boxes[i];
      if (b.r1 < y0 || b.r0 > y1 || b.c0 > b.c1) continue;
      int lo = b.c1 + 1, hi = b.c0 - 1;
      for (int y = std::max(y0, b.r0); y <= std::min(y1, b.r1); ++y) {
        int xl, xr;
        triangle_span(f.tris[i], y, b.c0, b.c1, xl, xr);
        if (xl <= xr) lo = std::min(lo, xl), hi = std::max(hi, xr);
      }
      if (lo > hi) continue;
      ranges.push_back({uint32_t(i), uint32_t(lo) / TILE_WIDTH, uint32_t(hi) / TILE_WIDTH});
      ++row.count[ranges.back()[1]], --row.count[ranges.back()[2] + 1];  // differences, summed below
    }
    std::vector<uint32_t> at(size_t(tiles_x) + 1, 0);  // each tile's next slot
    for (int tx = 0, sum = 0; tx < tiles_x; ++tx) {
      sum += int(row.count[size_t(tx)]);
      row.count[size_t(tx)] = uint32_t(sum);
      at[size_t(tx) + 1] = at[size_t(tx)] + uint32_t(sum);
      ++row.in_group[tile_group(uint(sum))];
    }
    row.tris.resize(at[size_t(tiles_x)]);
    for (const auto& [i, first, last] : ranges)
      for (uint32_t tx = first; tx <= last; ++tx) row.tris[at[tx]++] = i;
  }, 16);
  // The rows' tiles in place, group by group; each row's tiles of a group
  // after the rows above it.
  std::vector<std::array<uint32_t, TILE_GROUPS>> before(rows.size() + 1);  // per row, per group
  std::vector<uint32_t> tris_before(rows.size() + 1, 0);
  for (size_t ty = 0; ty < rows.size(); ++ty) {
    for (uint g = 0; g < TILE_GROUPS; ++g) before[ty + 1][g] = before[ty][g] + rows[ty].in_group[g];
    tris_before[ty + 1] = tris_before[ty] + uint32_t(rows[ty].tris.size());
  }
  f.tiles_in_group = before.back();
  f.tiles.resize(size_t(tiles_x) * size_t(tiles_y));
  f.tile_tris.resize(tris_before.back());
  parallel_for(rows.size(), [&](size_t ty) {
    const Row& row = rows[ty];
    std::copy(row.tris.begin(), row.tris.end(), f.tile_tris.begin() + tris_before[ty]);
    std::array<uint32_t, TILE_GROUPS> at;
    for (uint g = 0; g < TILE_GROUPS; ++g) at[g] = first_tile_of_group(f, g) + before[ty][g];
    uint32_t first = tris_before[ty];
    for (int tx = 0; tx < tiles_x; ++tx) {
      const uint32_t n = row.count[size_t(tx)];
      f.tiles[at[tile_group(n)]++] = TileEntry{uint(tx) * TILE_WIDTH, uint(ty) * TILE_ROWS, first, first + n};
      first += n;
    }
  }, 16);
}

uint32_t first_tile_of_group(const Frame& f, uint g) {
  uint32_t first = 0;
  for (uint h = 1; h < (g == 0 ? TILE_GROUPS : g); ++h) first += f.tiles_in_group[h];
  return first;
}

}  // namespace vks

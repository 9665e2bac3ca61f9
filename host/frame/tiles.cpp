#include "frame/tiles.h"

#include <algorithm>
#include <array>
#include <climits>
#include <memory>

#include "include/vkscan/unfilled.h"
#include "util/parallel.h"
#include "frame/setup.h"

namespace vks {

namespace {

// A triangle's tiles in one row of tiles, numbered row by row: those from the
// leftmost to the rightmost pixel it may cover in the row's pixel rows.
struct TileSpan {
  uint32_t tri, first, last;
};

// A block of consecutive triangles: its tile spans in triangle order, and per
// tile how many of them it lists there (later: where the next one goes).
struct Block {
  vkscan::Values<TileSpan> spans;  // resized unwritten: written before they are read, sized ahead (span_block)
  std::vector<uint32_t> count;
};

// Pixel boxes of at most kExactBox pixels are scanned pixel by pixel: such
// a triangle often covers no pixel centre at all (the 1M-triangle scene's
// mostly do not), and listing it would cost every pixel of a tile a test.
// Boxes of at most kBoxListed pixels are listed in every tile they touch: a
// few more tiles list them than they cover (the bunny's lists grow by a
// quarter, the tile pass does not slow), and it takes the host a third of
// the time of their spans. Larger ones by their
// spans (exact; the tiles between a row's ends conservative).
constexpr int kExactBox = 8, kBoxListed = 64;

// The first and last columns of [c0, c1] x [y0, y1] whose pixel centre t
// covers (lo > hi if none), by covers_pixel's edge functions stepped across
// the box: E = dx (py - ay) - dy (px - ax) falls by 256 dy a column and rises
// by 256 dx a row.
void covered_columns(const RasterTri& t, int c0, int c1, int y0, int y1, int& lo, int& hi) {
  const int xs[3] = {t.x0, t.x1, t.x2}, ys[3] = {t.y0, t.y1, t.y2};
  int64_t row_e[3], step_x[3], step_y[3];
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    row_e[k] = edge_at(xs[a], ys[a], xs[b], ys[b], c0, y0);
    step_x[k] = -(int64_t(ys[b]) - ys[a]) * SUBPIXEL_ONE, step_y[k] = (int64_t(xs[b]) - xs[a]) * SUBPIXEL_ONE;
  }
  for (int y = y0; y <= y1; ++y) {
    int64_t e[3] = {row_e[0], row_e[1], row_e[2]};
    for (int x = c0; x <= c1; ++x) {
      const bool inside = (e[0] | e[1] | e[2]) >= 0;  // no sign bit: no edge fails (branch-free)
      lo = std::min(lo, inside ? x : INT_MAX), hi = std::max(hi, inside ? x : INT_MIN);
      for (int k = 0; k < 3; ++k) e[k] += step_x[k];
    }
    for (int k = 0; k < 3; ++k) row_e[k] += step_y[k];
  }
}

void span_block(const Frame& f, size_t begin, size_t end, uint32_t tiles_x, uint32_t tiles, Block& block) {
  // Written by index into room sized ahead (the bunny's triangles make 1.96
  // spans each), not pushed back: a push's size check and store chained
  // through memory from one span to the next.
  auto& spans = block.spans;
  spans.resize(2 * (end - begin) + 2);
  size_t n = 0;
  block.count.assign(size_t(tiles) + 1, 0);
  uint32_t* const count = block.count.data();
  for (size_t i = begin; i < end; ++i) {
    const RasterTri& t = f.tris[i];
    const PixelBox b = pixel_box(t, f.width, f.height);
    if (b.c0 > b.c1 || b.r0 > b.r1) continue;
    const int area = (b.c1 - b.c0 + 1) * (b.r1 - b.r0 + 1);
    const uint32_t ty0 = uint32_t(b.r0) / TILE_ROWS, ty1 = uint32_t(b.r1) / TILE_ROWS;
    if (n + (ty1 - ty0) + 2 > spans.size()) spans.resize(2 * spans.size() + (ty1 - ty0) + 2);
    if (area > kExactBox && area <= kBoxListed && ty1 - ty0 <= 1) {
      // Most of the bunny's triangles: the box listed in one or two rows of
      // tiles, both rows written and the second kept or not without a branch
      // (which of the two it is is a coin toss for tiny triangles).
      const uint32_t second = ty1 - ty0, down = second * tiles_x, row = ty0 * tiles_x;
      const uint32_t first = row + uint32_t(b.c0) / TILE_WIDTH, last = row + uint32_t(b.c1) / TILE_WIDTH;
      spans[n] = {uint32_t(i), first, last}, spans[n + 1] = {uint32_t(i), first + down, last + down};
      n += 1 + second;
      ++count[first], --count[last + 1];  // summed below
      count[first + down] += second, count[last + down + 1] -= second;
      continue;
    }
    for (uint32_t ty = ty0; ty <= ty1; ++ty) {
      int lo = b.c1 + 1, hi = b.c0 - 1;
      const int y0 = std::max(b.r0, int(ty * TILE_ROWS)), y1 = std::min(b.r1, int((ty + 1) * TILE_ROWS) - 1);
      if (area <= kExactBox) {
        covered_columns(t, b.c0, b.c1, y0, y1, lo, hi);
      } else if (area <= kBoxListed) {
        lo = b.c0, hi = b.c1;
      } else {
        for (int y = y0; y <= y1; ++y) {
          int xl, xr;
          triangle_span(t, y, b.c0, b.c1, xl, xr);
          if (xl <= xr) lo = std::min(lo, xl), hi = std::max(hi, xr);
        }
      }
      if (lo > hi) continue;
      const uint32_t row = ty * tiles_x;
      const uint32_t first = row + uint32_t(lo) / TILE_WIDTH, last = row + uint32_t(hi) / TILE_WIDTH;
      spans[n++] = {uint32_t(i), first, last};
      ++count[first], --count[last + 1];  // summed below
    }
  }
  spans.resize(n);
  for (uint32_t k = 0, sum = 0; k < tiles; ++k) sum += count[k], count[k] = sum;
}

// Some rows of tiles: how many entries and tiles of each group they hold,
// then where their first entry and their first tile of each group go.
struct Band {
  uint32_t rows_begin, rows_end;
  uint64_t entries;
  std::array<uint32_t, TILE_GROUPS> in_group, at;
  uint32_t first_entry;
};

// A band's tiles' list lengths (summed over the blocks into listed[t]), its
// entries and its tiles of each group.
void count_band(const std::vector<Block>& block, uint32_t tiles_x, uint32_t* listed, Band& my) {
  uint64_t entries = 0;
  uint32_t in_group[TILE_GROUPS] = {};  // in registers: an increment in memory per tile chained store to load
  for (uint32_t t = my.rows_begin * tiles_x; t < my.rows_end * tiles_x; ++t) {
    uint32_t n = 0;
    for (const Block& b : block) n += b.count[t];
    listed[t] = n, entries += n;
    for (uint g = 0; g < TILE_GROUPS; ++g) in_group[g] += tile_group(n) == g;
  }
  my.entries = entries;
  std::copy(in_group, in_group + TILE_GROUPS, my.in_group.begin());
}

// A band's tiles placed in their groups (row by row) with their lists' ends;
// each block's count becomes the slot of its next triangle in the tile's list.
void place_band(Frame& f, std::vector<Block>& block, uint32_t tiles_x, const uint32_t* listed, const Band& my) {
  std::array<uint32_t, TILE_GROUPS> place = my.at;
  uint32_t entry = my.first_entry;
  for (uint32_t ty = my.rows_begin, t = ty * tiles_x; ty < my.rows_end; ++ty) {
    for (uint32_t tx = 0; tx < tiles_x; ++tx, ++t) {
      f.tiles[place[tile_group(listed[t])]++] = TileEntry{tx * TILE_WIDTH, ty * TILE_ROWS, entry, entry + listed[t]};
      for (Block& b : block) {
        const uint32_t n = b.count[t];
        b.count[t] = entry, entry += n;
      }
    }
  }
}

}  // namespace

bool tile_frame(Frame& f, uint32_t max_mean_list) {
  f.tiles_in_group = {};
  const uint32_t tiles_x = (uint32_t(f.width) + TILE_WIDTH - 1) / TILE_WIDTH;
  const uint32_t tiles = tiles_x * ((uint32_t(f.height) + TILE_ROWS - 1) / TILE_ROWS);
  // One block of triangles per thread (not parallel_blocks' four: each block
  // keeps a count per tile, and the placement below sums them, so more blocks
  // cost more than they balance); a block's spans are listed after the blocks
  // before it, so each tile lists its triangles in raster-record order.
  const size_t blocks = std::clamp<size_t>(f.tris.size() / 2048, 1, WorkerPool::get().workers() + 1);
  const size_t per_block = (f.tris.size() + blocks - 1) / blocks;
  std::vector<Block> block(blocks);
  parallel_for(
      blocks,
      [&](size_t k) {
        span_block(f, std::min(k * per_block, f.tris.size()), std::min((k + 1) * per_block, f.tris.size()), tiles_x,
                   tiles, block[k]);
      },
      1);
  // The rows of tiles in bands, one per thread: each band's counts, the
  // bands' first entries and places in the groups (serial, a few sums), then
  // each band's tiles placed (placing them serially was a host stage of its own).
  const uint32_t tiles_y = tiles / tiles_x;
  const uint32_t bands = uint32_t(std::min<size_t>(WorkerPool::get().workers() + 1, tiles_y));
  std::vector<Band> band(bands);
  const auto listed = std::make_unique_for_overwrite<uint32_t[]>(tiles);
  parallel_for(
      bands,
      [&](size_t k) {
        band[k].rows_begin = uint32_t(k * tiles_y / bands), band[k].rows_end = uint32_t((k + 1) * tiles_y / bands);
        count_band(block, tiles_x, listed.get(), band[k]);
      },
      1);
  uint64_t entries = 0;
  for (const Band& b : band) {
    entries += b.entries;
    for (uint g = 0; g < TILE_GROUPS; ++g) f.tiles_in_group[g] += b.in_group[g];
  }
  if (entries > uint64_t(max_mean_list) * (tiles - f.tiles_in_group[0])) {
    f.tiles_in_group = {};
    f.tiles.clear(), f.tile_tris.clear();
    return false;
  }
  // Each tile's place in its group (row by row) and its list's (tile by tile);
  // each block's count becomes the slot of its next triangle there. Every
  // tile and entry is written below: kept from the last frame, they are
  // resized, not cleared and zero-filled.
  f.tiles.resize(tiles);
  f.tile_tris.resize(entries);
  std::array<uint32_t, TILE_GROUPS> at;
  for (uint g = 0; g < TILE_GROUPS; ++g) at[g] = first_tile_of_group(f, g);
  uint32_t first = 0;
  for (Band& b : band) {
    b.first_entry = first, first += uint32_t(b.entries);
    b.at = at;
    for (uint g = 0; g < TILE_GROUPS; ++g) at[g] += b.in_group[g];
  }
  parallel_for(
      bands, [&](size_t k) { place_band(f, block, tiles_x, listed.get(), band[k]); }, 1);
  parallel_for(
      blocks,
      [&](size_t k) {
        for (const TileSpan& s : block[k].spans)
          for (uint32_t t = s.first; t <= s.last; ++t) f.tile_tris[block[k].count[t]++] = s.tri;
      },
      1);
  return true;
}

uint32_t first_tile_of_group(const Frame& f, uint g) {
  uint32_t first = 0;
  for (uint h = 1; h < (g == 0 ? TILE_GROUPS : g); ++h) first += f.tiles_in_group[h];
  return first;
}

}  // namespace vks

// The tile path (textbook ch. 18's scanline rasterization, tile by tile), shared
// by tiles.comp, the host's binning (host/frame/tiles.cpp) and the tests. One
// kernel finds each pixel's nearest triangle and shades it: no z-buffer to
// clear, no 64-bit atomics and no second pass over the pixels. Each tile of
// TILE_WIDTH x TILE_ROWS pixels lists the triangles that may cover it; a
// pixel's winner is the largest depth_key of those covering it, as the
// z-buffer's atomicMax keeps (raster.h), so both paths agree bit for bit.
#ifndef VKSCAN_TILES_H
#define VKSCAN_TILES_H
#include "raster.h"
#include "shade.h"

#define TILE_WIDTH 8u  // pixels across: one per invocation
#define TILE_ROWS 8u   // rows each invocation walks

// The tiles are grouped by the number of triangles they list (tiles.comp's
// constant_id 9, kListed, says which group a dispatch takes): 1 to
// TILE_PRELOAD_MAX, whose shading inputs an invocation loads once for its
// column (a pixel picks its triangle's by id) instead of once per pixel;
// TILE_LISTED_SEVERAL, more than that; 0, none (the background, where only
// the linear color and the AOVs are written). The 4K Cornell box lists one
// triangle in 77% of its tiles with triangles and two in 21%.
#define TILE_PRELOAD_MAX 2u
#define TILE_LISTED_SEVERAL (TILE_PRELOAD_MAX + 1u)
#define TILE_GROUPS (TILE_LISTED_SEVERAL + 1u)
SHARED_FN uint tile_group(uint listed) { return min(listed, TILE_LISTED_SEVERAL); }

#define TILES_BINDING_ZBUF SHADE_BINDING_ZBUF
#define TILES_BINDING_ENTRIES SHADE_BINDING_RUNS
#define TILES_BINDING_TILE_TRIS SHADE_BINDING_LBUF
#define TILES_BINDING_RASTER_TRIS SHADE_BINDING_POINT_COLORS  // the tile path draws no points
#define TILES_BINDING_COUNTERS 16
#define TILES_BINDING_COUNT 17
// The shading pass's texel bindings but the z-buffer (written here) and the
// run list and line buffer (here the tiles and their triangle lists).
#define TILES_TEXEL_BINDINGS                                                                                           \
  ((SHADE_TEXEL_BINDINGS & ~(uint64_t(15) << (4 * SHADE_BINDING_ZBUF)) & ~(uint64_t(15) << (4 * SHADE_BINDING_LBUF)) & \
    ~(uint64_t(15) << (4 * SHADE_BINDING_POINT_COLORS))) |                                                             \
   TEXEL_BINDING(TILES_BINDING_ENTRIES, 4) | TEXEL_BINDING(TILES_BINDING_TILE_TRIS, 1) |                               \
   TEXEL_BINDING(TILES_BINDING_RASTER_TRIS, 2))

// A tile: its first pixel and its triangles, tile_tris[first, end) (indices
// into the frame's raster records, in order).
struct TileEntry {
  uint x0, y0;
  uint first, end;
};
SHARED_STRUCT(TileEntry, 16);

struct TilesPush {
  ShadePush shade;
  uint tile_first, tile_count;  // the entries this dispatch takes
  uint pad0, pad1;
};
SHARED_STRUCT(TilesPush, 112);

// shadow_tiles.comp: pass 1 of the shadows on the tile path, a shadow map's
// z-buffer keys found tile by tile as tiles.comp finds the view's (the host
// fills the maps with 0 first, so the tiles no triangle reaches are skipped).
#define SHADOW_TILES_BINDING_TEXELS 0
#define SHADOW_TILES_BINDING_ENTRIES 1
#define SHADOW_TILES_BINDING_TILE_TRIS 2
#define SHADOW_TILES_BINDING_RASTER_TRIS 3
#define SHADOW_TILES_BINDING_COUNT 4
#define SHADOW_TILES_TEXEL_BINDINGS                                                                    \
  (TEXEL_BINDING(SHADOW_TILES_BINDING_ENTRIES, 4) | TEXEL_BINDING(SHADOW_TILES_BINDING_TILE_TRIS, 1) | \
   TEXEL_BINDING(SHADOW_TILES_BINDING_RASTER_TRIS, 2))

struct ShadowTilesPush {
  uint size;        // the map's side, in texels
  uint offset;      // its first texel in the shadow buffer
  uint tile_count;  // the tiles with triangles, entries [0, tile_count)
  uint passes;      // the tiles a subgroup takes one after another
};
SHARED_STRUCT(ShadowTilesPush, 16);

// Edge a->b's function at the centre of pixel (x, y) less its fill-rule
// threshold: the pixel passes the edge exactly when this is >= 0, the test
// clip_span_to_edge solves for a whole row. It grows by (bx - ax) * 256 per row.
SHARED_FN int64_t edge_at(int ax, int ay, int bx, int by, int x, int y) {
  int64_t dx = int64_t(bx) - int64_t(ax);
  int64_t dy = int64_t(by) - int64_t(ay);
  int64_t t = is_top_left(dx, dy) ? int64_t(0) : int64_t(1);
  int64_t px = int64_t(x) * SUBPIXEL_ONE + SUBPIXEL_HALF, py = int64_t(y) * SUBPIXEL_ONE + SUBPIXEL_HALF;
  return dx * (py - int64_t(ay)) - dy * (px - int64_t(ax)) - t;
}

// Whether triangle t covers the centre of pixel (x, y).
SHARED_FN bool covers_pixel(RasterTri t, int x, int y) {
  return edge_at(t.x0, t.y0, t.x1, t.y1, x, y) >= 0 && edge_at(t.x1, t.y1, t.x2, t.y2, x, y) >= 0 &&
         edge_at(t.x2, t.y2, t.x0, t.y0, x, y) >= 0;
}

#endif

// Triangle rasterization, shared by raster.comp and the CPU reference.
// Textbook ch. 18: a triangle is split into horizontal spans whose end points
// come from its edges, then each span is filled. Here the end points are
// computed exactly from integer edge functions (8 subpixel bits, pixel
// centres at +0.5, top-left rule), so a span holds exactly the pixels an
// edge-function test would accept, and both backends agree bit for bit.
#ifndef VKSCAN_RASTER_H
#define VKSCAN_RASTER_H
#include "bridge.h"

#define SUBPIXEL_BITS 8
#define SUBPIXEL_ONE 256
#define SUBPIXEL_HALF 128

#define RASTER_BINDING_TRIS 0
#define RASTER_BINDING_JOBS 1
#define RASTER_BINDING_ZBUF 2
#define RASTER_BINDING_COUNT 3
// The triangles and jobs are read as texel buffers of one word per texel
// (raster.comp): lavapipe loads a storage buffer's struct word by word, lane
// by lane, with two branches each.
#define RASTER_TEXEL_BINDINGS (TEXEL_BINDING(RASTER_BINDING_TRIS, 1) | TEXEL_BINDING(RASTER_BINDING_JOBS, 1))
#define RASTER_GROUP_SIZE 64

// Rows of a large triangle are split into jobs of at most about this many
// pixels, so that no invocation fills a whole screen-sized triangle alone.
#define RASTER_JOB_PIXELS 2048

// One triangle (or clipped piece) after setup. Vertices are device
// coordinates in 1/256 pixel, y down, ordered so that the interior has
// positive edge functions. Depth is the reversed window depth (near 1,
// far 0), a plane in subpixel units around vertex 0.
struct RasterTri {
  int x0, y0, x1, y1, x2, y2;
  float z0, dzdx, dzdy;  // depth at vertex 0 and its step per subpixel unit
  uint id;               // 1 + index of the original triangle in scene order
};
SHARED_STRUCT(RasterTri, 40);

// A band of rows [row_begin, row_end] of one triangle, clamped to the image.
struct RasterJob {
  uint tri;
  int row_begin, row_end;
  int col_begin;  // bounding box columns, clamped to the image
  int col_end;
};
SHARED_STRUCT(RasterJob, 20);

// The raster records' decoders (raster.comp reads them from views of one
// word per texel, tiles.comp from views of two): a RasterTri is five pairs of
// words, named field by field once here.
struct RasterTriTexels {
  uvec2 t[5];
};
SHARED_FN RasterTri raster_tri_of(RasterTriTexels r) {
  RasterTri t;
  t.x0 = int(r.t[0].x), t.y0 = int(r.t[0].y), t.x1 = int(r.t[1].x), t.y1 = int(r.t[1].y);
  t.x2 = int(r.t[2].x), t.y2 = int(r.t[2].y), t.z0 = uintBitsToFloat(r.t[3].x), t.dzdx = uintBitsToFloat(r.t[3].y);
  t.dzdy = uintBitsToFloat(r.t[4].x), t.id = r.t[4].y;
  return t;
}
// Record i from a view of one word per texel (raster.comp) or of two (tiles.comp).
SHARED_FN RasterTriTexels raster_tri_words_at(usamplerBuffer words, uint i) {
  RasterTriTexels r;
  for (uint q = 0u; q < 5u; ++q)
    r.t[q] = uvec2(texelFetch(words, int(10u * i + 2u * q)).x, texelFetch(words, int(10u * i + 2u * q + 1u)).x);
  return r;
}
SHARED_FN RasterTriTexels raster_tri_texels_at(usamplerBuffer pairs, uint i) {
  RasterTriTexels r;
  for (uint q = 0u; q < 5u; ++q) {
    uvec4 p = texelFetch(pairs, int(5u * i + q));
    r.t[q] = uvec2(p.x, p.y);
  }
  return r;
}
SHARED_FN RasterJob raster_job_at(usamplerBuffer words, uint i) {
  RasterJob j;
  j.tri = texelFetch(words, int(5u * i)).x, j.row_begin = int(texelFetch(words, int(5u * i + 1u)).x);
  j.row_end = int(texelFetch(words, int(5u * i + 2u)).x), j.col_begin = int(texelFetch(words, int(5u * i + 3u)).x);
  j.col_end = int(texelFetch(words, int(5u * i + 4u)).x);
  return j;
}

struct RasterPush {
  uint width, height;
  uint job_count;
  // Added to y * width + x (mod 2^32): the first entry of this image in the
  // z-buffer (shadow maps share one buffer), or -row0 * width for a band of
  // rows starting at row0 (jobs of a band touch only its rows).
  uint zbuf_offset;
};
SHARED_STRUCT(RasterPush, 16);

// floor(n / d) for d > 0 using only divisions of non-negative numbers
// (GLSL leaves the sign of integer division of negatives loosely defined).
SHARED_FN int64_t floor_div_pos(int64_t n, int64_t d) {
  if (n >= 0) return n / d;
  return -((-n + d - int64_t(1)) / d);
}

// clamp(floor(n / d), lo, hi) for d > 0 and lo <= hi, exactly, without a
// 64-bit division (lavapipe runs those lane by lane: they were 40% of the
// bunny's raster pass, 50% of the 1M-triangle one). A float estimate is
// clamped, then corrected by one exact step: wherever floor(n / d) lies in
// [lo, hi] (pixel columns, |n / d| < 2^16), the estimate's relative error of
// 3 * 2^-24 keeps it within 1; outside, the clamp alone is exact.
SHARED_FN int clamped_floor_div(int64_t n, int64_t d, int lo, int hi) {
  int c = int(clamp(floor(float(n) / float(d)), float(lo), float(hi)));
  int64_t cd = int64_t(c) * d;
  if (c > lo && cd > n) return c - 1;
  if (c < hi && cd + d <= n) return c + 1;
  return c;
}

// True for a top edge (horizontal, interior below in y-down images) or a
// left edge (the interior to its right), for the canonical orientation.
SHARED_FN bool is_top_left(int64_t dx, int64_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

// Narrows [xl, xr] to the pixels of row y whose centre passes the edge a->b:
// E = dx*(py - ay) - dy*(px - ax) > 0, or = 0 on a top or left edge, with
// px = 256x + 128. E is linear in x, so the bound is one exact division.
SHARED_FN void clip_span_to_edge(int ax, int ay, int bx, int by, int y, INOUT(int) xl, INOUT(int) xr) {
  int64_t dx = int64_t(bx) - int64_t(ax);
  int64_t dy = int64_t(by) - int64_t(ay);
  int64_t t = is_top_left(dx, dy) ? int64_t(0) : int64_t(1);  // E >= t
  int64_t py = int64_t(y) * SUBPIXEL_ONE + SUBPIXEL_HALF;
  // E(x) = k - 256*dy*x, k = dx*(py - ay) - dy*(128 - ax); need E(x) - t >= 0.
  int64_t k = dx * (py - int64_t(ay)) - dy * (int64_t(SUBPIXEL_HALF) - int64_t(ax)) - t;
  if (dy == 0) {
    if (k < 0) xr = xl - 1;  // the whole row fails this edge
  } else if (dy > 0) {
    xr = clamped_floor_div(k, dy * SUBPIXEL_ONE, xl - 1, xr);  // x <= floor(k / (256 dy))
  } else {
    xl = -clamped_floor_div(k, -dy * SUBPIXEL_ONE, -(xr + 1), -xl);  // x >= ceil(-k / (256 |dy|))
  }
}

// The span of row y: the pixels [xl, xr] inside the triangle (empty if xl > xr),
// starting from the clamped bounding box columns [col_begin, col_end].
SHARED_FN void triangle_span(RasterTri t, int y, int col_begin, int col_end, OUT(int) xl, OUT(int) xr) {
  xl = col_begin;
  xr = col_end;
  clip_span_to_edge(t.x0, t.y0, t.x1, t.y1, y, xl, xr);
  clip_span_to_edge(t.x1, t.y1, t.x2, t.y2, y, xl, xr);
  clip_span_to_edge(t.x2, t.y2, t.x0, t.y0, y, xl, xr);
}

// Reversed depth at the centre of pixel (x, y), clamped to [0, 1]. The offsets
// are exact integers, so both backends round the same two products.
SHARED_FN float depth_at(RasterTri t, int x, int y) {
  precise float ox = float(x * SUBPIXEL_ONE + SUBPIXEL_HALF - t.x0);
  precise float oy = float(y * SUBPIXEL_ONE + SUBPIXEL_HALF - t.y0);
  precise float z = t.z0 + t.dzdx * ox + t.dzdy * oy;
  return clamp(z, 0.0f, 1.0f);
}

// z-buffer entry: depth bits high (non-negative floats order like their bits),
// the inverted id low, so atomicMax keeps the nearest fragment and, at equal
// depth, the lower id. 0 is the cleared buffer (background).
SHARED_FN uint64_t depth_key(float z, uint id) {
  return (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(0xFFFFFFFFu - id);
}
SHARED_FN uint key_id(uint64_t key) {
  return key == uint64_t(0) ? 0u : 0xFFFFFFFFu - uint(key & uint64_t(0xFFFFFFFFu));
}
SHARED_FN float key_depth(uint64_t key) { return uintBitsToFloat(uint(key >> 32)); }

#endif

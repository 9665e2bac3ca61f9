// GLSL only: the visibility half of the tile path (tiles.h), shared by
// tiles.comp (the view) and shadow_tiles.comp (the shadow maps). A kernel
// declares `tile_tri_texels` (a tile's triangle list) and `raster_tri_texels`
// (the raster records) before including it, and sets `lane_linear`. It also
// defines what a pixel keeps: TILE_KEY, a type whose max is the nearest
// fragment, and TILE_KEY_OF(depth, id), a fragment's (0: none): the view's
// z-buffer key (raster.h: depth_key), which says which triangle is nearest,
// or a shadow map's depth bits alone (non-negative floats order like their
// bits), half the width where no triangle's id is needed.
#ifndef VKSCAN_TILE_COLUMNS_H
#define VKSCAN_TILE_COLUMNS_H
#include "tiles.h"
#extension GL_KHR_shader_subgroup_shuffle : require

// This invocation's place in the dispatch, counted by subgroups, so that the
// TILE_WIDTH columns of a tile are consecutive lanes of one subgroup (or of
// TILE_WIDTH / gl_SubgroupSize consecutive subgroups, when those are smaller).
uint lane_linear;

void set_lane_linear(uint group_size) {
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  lane_linear = group * group_size + gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID;
}

// Keeps in key[r] the nearest of t's fragments and key[r]'s at pixel
// (x, y0 + r), r < TILE_ROWS.
void nearest_in_column(RasterTri t, int x, int y0, inout TILE_KEY key[TILE_ROWS]) {
  int64_t e0 = edge_at(t.x0, t.y0, t.x1, t.y1, x, y0), e1 = edge_at(t.x1, t.y1, t.x2, t.y2, x, y0),
          e2 = edge_at(t.x2, t.y2, t.x0, t.y0, x, y0);
  int64_t s0 = (int64_t(t.x1) - int64_t(t.x0)) * SUBPIXEL_ONE, s1 = (int64_t(t.x2) - int64_t(t.x1)) * SUBPIXEL_ONE,
          s2 = (int64_t(t.x0) - int64_t(t.x2)) * SUBPIXEL_ONE;
  for (uint r = 0u; r < TILE_ROWS; ++r) {  // constant bounds: unrolled, key[] in registers
    if (e0 >= 0 && e1 >= 0 && e2 >= 0) key[r] = max(key[r], TILE_KEY_OF(depth_at(t, x, y0 + int(r)), t.id));
    e0 += s0, e1 += s1, e2 += s2;
  }
}

// The nearest fragment of every triangle tile `entry` lists, at each pixel
// of column x. The tile's w lanes of this subgroup load w listed triangles
// at once, one each, and hand them round by subgroupShuffle: lavapipe
// gathers a texel fetch lane by lane even where every lane asks for the same one.
void nearest_of_listed(uvec4 entry, int x, int y0, inout TILE_KEY key[TILE_ROWS]) {
  const uint w = min(TILE_WIDTH, gl_SubgroupSize), base = gl_SubgroupInvocationID & ~(w - 1u);
  uint listed = entry.w - entry.z;
  for (uint k0 = 0u; k0 < listed; k0 += w) {
    uint mine = min(k0 + gl_SubgroupInvocationID - base, listed - 1u);
    RasterTriTexels mine_texels =
        raster_tri_texels_at(raster_tri_texels, texelFetch(tile_tri_texels, int(entry.z + mine)).x);
    uint n = min(w, listed - k0);
    for (uint j = 0u; j < n; ++j) {
      RasterTriTexels r;
      for (uint q = 0u; q < 5u; ++q) r.t[q] = subgroupShuffle(mine_texels.t[q], base + j);
      nearest_in_column(raster_tri_of(r), x, y0, key);
    }
  }
}

#endif

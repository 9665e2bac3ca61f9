#version 460
// Pass 1 of the shadows (textbook 18.3) on the tile path (shared/tiles.h):
// the nearest triangle at each texel of a shadow map, found column by column
// as tiles.comp finds the view's, and stored as the z-buffer key raster.comp
// would leave there. No atomics and no second pass: each texel is written
// once, by the invocation that walks its column.
#extension GL_GOOGLE_include_directive : require
#include "shared/tiles.h"
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = SHADOW_TILES_BINDING_TEXELS) writeonly buffer Texels { uint64_t texels[]; };
layout(binding = SHADOW_TILES_BINDING_ENTRIES) uniform usamplerBuffer tile_texels;
layout(binding = SHADOW_TILES_BINDING_TILE_TRIS) uniform usamplerBuffer tile_tri_texels;
layout(binding = SHADOW_TILES_BINDING_RASTER_TRIS) uniform usamplerBuffer raster_tri_texels;
layout(push_constant) uniform Push { ShadowTilesPush push; };
ShadowTilesPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

#include "shared/tile_columns.h"

void store_tile_column(uint tile) {
  uvec4 entry = texelFetch(tile_texels, int(tile));
  int x = int(entry.x + lane_linear % TILE_WIDTH), y0 = int(entry.y);
  uint64_t key[TILE_ROWS];
  for (uint r = 0u; r < TILE_ROWS; ++r) key[r] = uint64_t(0);
  nearest_of_listed(entry, x, y0, key);
  [[unroll]] for (uint r = 0u; r < TILE_ROWS; ++r) {
    uint y = uint(y0) + r;
    if (uint(x) < pc.size && y < pc.size && key[r] != uint64_t(0)) texels[pc.offset + y * pc.size + uint(x)] = key[r];
  }
}

void main() {
  pc = push;
  set_lane_linear(SHADE_GROUP_SIZE);
  uint first = lane_linear / TILE_WIDTH * pc.passes;
  [[dont_unroll]] for (uint i = 0u; i < pc.passes && first + i < pc.tile_count; ++i) store_tile_column(first + i);
}

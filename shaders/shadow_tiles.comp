#version 460
// Pass 1 of the shadows (textbook 18.3) on the tile path (shared/tiles.h):
// the nearest depth at each texel of a shadow map, found column by column as
// tiles.comp finds the view's nearest triangle, and stored as the high word
// of the z-buffer key raster.comp would leave there (the low word, which
// triangle it is, stays 0: the lookups read the depth alone, shadow.h). No
// atomics and no second pass: each texel is written once, by the invocation
// that walks its column.
#extension GL_GOOGLE_include_directive : require
#include "shared/tiles.h"
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = SHADOW_TILES_BINDING_TEXELS) writeonly buffer Texels { uint texel_words[]; };
layout(binding = SHADOW_TILES_BINDING_ENTRIES) uniform usamplerBuffer tile_texels;
layout(binding = SHADOW_TILES_BINDING_TILE_TRIS) uniform usamplerBuffer tile_tri_texels;
layout(binding = SHADOW_TILES_BINDING_RASTER_TRIS) uniform usamplerBuffer raster_tri_texels;
layout(push_constant) uniform Push { ShadowTilesPush push; };
ShadowTilesPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)

#define TILE_KEY uint  // the depth's bits: which triangle it is, the lookups do not ask
#define TILE_KEY_OF(depth, id) floatBitsToUint(depth)
#include "shared/tile_columns.h"

void store_tile_column(uint tile) {
  uvec4 entry = texelFetch(tile_texels, int(tile));
  int x = int(entry.x + lane_linear % TILE_WIDTH), y0 = int(entry.y);
  uint depth[TILE_ROWS];
  for (uint r = 0u; r < TILE_ROWS; ++r) depth[r] = 0u;
  nearest_of_listed(entry, x, y0, depth);
  [[unroll]] for (uint r = 0u; r < TILE_ROWS; ++r) {
    uint y = uint(y0) + r;
    // A key's high word (little-endian): the buffer's texels are 64-bit keys.
    if (uint(x) < pc.size && y < pc.size && depth[r] != 0u)
      texel_words[2u * (pc.offset + y * pc.size + uint(x)) + 1u] = depth[r];
  }
}

void main() {
  pc = push;
  set_lane_linear(SHADE_GROUP_SIZE);
  uint first = lane_linear / TILE_WIDTH * pc.passes;
  [[dont_unroll]] for (uint i = 0u; i < pc.passes && first + i < pc.tile_count; ++i) store_tile_column(first + i);
}

// The host's half of the tile path (shaders/shared/tiles.h): whether a frame
// takes it, and the tiles' triangle lists.
#pragma once
#include "frame.h"

namespace vks {

// Every triangle's pixel box holds at least TILE_LARGE_PIXELS pixels (and
// there is no line to draw; tile_frame's caller checks that).
bool all_triangles_large(const Frame& f);

// Fills f.tiles, f.tiles_in_group and f.tile_tris: the tiles some triangle
// may cover first (tiles_with_triangles(f) of them, each listing its triangles
// in raster-record order), group by group (tile_group: those that list one
// triangle, then two, ..., then several), then the others (empty lists); each
// group in row-major order.
void tile_frame(Frame& f);

// Where group g's tiles begin in f.tiles.
uint32_t first_tile_of_group(const Frame& f, uint g);

}  // namespace vks

// The host's half of the tile path (shaders/shared/tiles.h): whether a frame
// takes it, and the tiles' triangle lists.
#pragma once
#include "frame.h"

namespace vks {

// Every triangle's pixel box holds at least TILE_LARGE_PIXELS pixels (and
// there is no line to draw; tile_frame's caller checks that).
bool all_triangles_large(const Frame& f);

// Fills f.tiles and f.tile_tris: the tiles some triangle may cover first
// (f.tiles_with_triangles of them, in row-major order, each listing its
// triangles in raster-record order), then the others (empty lists).
void tile_frame(Frame& f);

}  // namespace vks

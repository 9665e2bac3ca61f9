// The host's half of the tile path (shaders/shared/tiles.h): whether a frame
// takes it, and the tiles' triangle lists.
#pragma once
#include "frame/frame.h"

namespace vks {

// A frame without lines takes the tile path unless its tiles with triangles
// list more than this many on average: each listed triangle is tested at
// every pixel of its tile, where the raster pass visits its own pixels only.
// On lavapipe the tile path was the faster at every density measured (stacks
// of spheres listing 128, 275 and 429 on average; docs/performance.md).
constexpr uint32_t kTileMeanListMax = 256;

// Fills f.tiles, f.tiles_in_group and f.tile_tris: the tiles some triangle
// may cover first (tiles_with_triangles(f) of them, each listing its triangles
// in raster-record order), group by group (tile_group: those that list one
// triangle, then two, ..., then several), then the others (empty lists); each
// group in row-major order. Leaves them empty and returns false (the raster
// path) where the tiles with triangles list more than max_mean_list on average.
bool tile_frame(Frame& f, uint32_t max_mean_list = UINT32_MAX);

// Where group g's tiles begin in f.tiles.
uint32_t first_tile_of_group(const Frame& f, uint g);

}  // namespace vks

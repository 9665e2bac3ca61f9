// Every compute kernel the host dispatches and the interface it binds: the
// single place where a kernel's file, binding count, push-constant size and
// group size are paired (the GPU renderer creates its pipelines from it, and
// runtime shaders are checked against it).
#pragma once
#include <cstdint>

#include "shaders/shared/hemicube.h"
#include "shaders/shared/lines.h"
#include "shaders/shared/points.h"
#include "shaders/shared/raster.h"
#include "shaders/shared/shade.h"
#include "shaders/shared/tiles.h"

namespace vks {

struct KernelSpec {
  const char* file;   // under shaders/ (and a --shaders folder)
  uint32_t bindings;  // buffers 0 .. bindings - 1
  // TEXEL_BINDING(i, words): binding i is read as a usamplerBuffer of 1, 2 or
  // 4 32-bit words per texel (an R32/RG32/RGBA32_UINT view); the others are
  // storage buffers. lavapipe loads a storage buffer word by word, lane by lane,
  // with two branches each; a texel fetch is one branch-free gather of up to 16
  // bytes per lane: per-pixel lookups are several times faster.
  uint64_t texel_bindings;
  uint32_t push_size;
  uint32_t group_size;
};

enum KernelId {
  kRaster,
  kRasterLines,
  kLightCorners,
  kHemicubeSum,
  kClassify,
  kShade,
  kTiles,
  kShadowTiles,
  kRasterPoints,
  kKernelCount
};

inline constexpr KernelSpec kKernels[kKernelCount] = {
    {"raster.comp", RASTER_BINDING_COUNT, RASTER_TEXEL_BINDINGS, sizeof(RasterPush), RASTER_GROUP_SIZE},
    {"raster_lines.comp", LINES_BINDING_COUNT, 0, sizeof(LinePush), LINES_GROUP_SIZE},
    {"light_corners.comp", CORNERS_BINDING_COUNT, 0, sizeof(CornersPush), SHADE_GROUP_SIZE},
    {"hemicube_sum.comp", HEMICUBE_BINDING_COUNT, 0, sizeof(HemicubePush), HEMICUBE_GROUP_SIZE},
    {"classify.comp", CLASSIFY_BINDING_COUNT, CLASSIFY_TEXEL_BINDINGS, sizeof(ClassifyPush), SHADE_GROUP_SIZE},
    {"shade.comp", SHADE_BINDING_COUNT, SHADE_TEXEL_BINDINGS, sizeof(ShadePush), SHADE_GROUP_SIZE},
    {"tiles.comp", TILES_BINDING_COUNT, TILES_TEXEL_BINDINGS, sizeof(TilesPush), SHADE_GROUP_SIZE},
    {"shadow_tiles.comp", SHADOW_TILES_BINDING_COUNT, SHADOW_TILES_TEXEL_BINDINGS, sizeof(ShadowTilesPush),
     SHADE_GROUP_SIZE},
    {"raster_points.comp", POINTS_BINDING_COUNT, 0, sizeof(PointsPush), POINTS_GROUP_SIZE},
};

}  // namespace vks

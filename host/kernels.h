// Every compute kernel the host dispatches and the interface it binds: the
// single place where a kernel's file, binding count, push-constant size and
// group size are paired (the GPU renderer creates its pipelines from it, and
// runtime shaders are checked against it).
#pragma once
#include <cstdint>

#include "../shaders/shared/hemicube.h"
#include "../shaders/shared/lines.h"
#include "../shaders/shared/raster.h"
#include "../shaders/shared/shade.h"

namespace vks {

struct KernelSpec {
  const char* file;   // under shaders/ (and a --shaders folder)
  uint32_t bindings;  // storage buffers 0 .. bindings - 1
  uint32_t push_size;
  uint32_t group_size;
};

enum KernelId { kRaster, kRasterLines, kLightCorners, kHemicubeSum, kShade, kKernelCount };

inline constexpr KernelSpec kKernels[kKernelCount] = {
    {"raster.comp", RASTER_BINDING_COUNT, sizeof(RasterPush), RASTER_GROUP_SIZE},
    {"raster_lines.comp", LINES_BINDING_COUNT, sizeof(LinePush), LINES_GROUP_SIZE},
    {"light_corners.comp", CORNERS_BINDING_COUNT, sizeof(CornersPush), SHADE_GROUP_SIZE},
    {"hemicube_sum.comp", HEMICUBE_BINDING_COUNT, sizeof(HemicubePush), HEMICUBE_GROUP_SIZE},
    {"shade.comp", SHADE_BINDING_COUNT, sizeof(ShadePush), SHADE_GROUP_SIZE},
};

}  // namespace vks

// The scalar CPU reference: the same frame, the same spans, depth formula,
// z-buffer keys and shading functions (shaders/shared/), one pixel at a time.
#pragma once
#include "frame/frame.h"

namespace vks {

// With `aovs` the normal and albedo AOVs are filled too.
FrameImages render_cpu(const Frame& frame, bool aovs = false);

// The z-buffer alone (depth | inverted id keys), as raster.comp leaves it.
std::vector<uint64_t> rasterize(const Frame& frame);

// Number of triangles (or pieces) covering each pixel, for coverage tests:
// a closed mesh has no holes and no pixel drawn twice on a shared edge.
std::vector<uint32_t> coverage_count(const Frame& frame);

}  // namespace vks

// Pass 1 of shadow mapping (textbook 18.3): the maps of every shadow-casting light
// as raster-only frames of the same meshes, seen from the light.
#pragma once
#include <vector>

#include "frame/frame.h"

namespace vks {

// The shadow buffer's budget: one storage buffer binding on lavapipe (128 MiB).
constexpr uint64_t kShadowBufferBytes = 128ull << 20;

// Fills frame.shadow_maps and frame.shadow_frames for the lights whose
// shadow_maps field asks for shadows (1), and points each light at its maps.
// `keep`: the maps of the frame before hold; no shadow frame is built.
void add_shadow_maps(const std::vector<Mesh>& meshes, const ShadowSettings& s, Frame& frame, bool keep = false);

}  // namespace vks

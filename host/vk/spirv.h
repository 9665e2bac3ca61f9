// SPIR-V of the kernels, compiled by glslang at build time and embedded.
#pragma once
#include <cstdint>
#include <span>

#include <string>
#include <utility>
#include <vector>

namespace vks::spirv {
// Every embedded module with a file name (raster.comp.spv, ...).
std::vector<std::pair<std::string, std::span<const uint32_t>>> all();
std::span<const uint32_t> raster();
std::span<const uint32_t> raster_lines();
std::span<const uint32_t> light_corners();
std::span<const uint32_t> hemicube_sum();
std::span<const uint32_t> shade();
std::span<const uint32_t> peer_vert();
std::span<const uint32_t> baseline_vert();
std::span<const uint32_t> baseline_frag();
std::span<const uint32_t> peer_frag();
}  // namespace vks::spirv

// SPIR-V of the kernels, compiled by glslang at build time and embedded.
#pragma once
#include <cstdint>
#include <span>

#include <string>
#include <utility>
#include <vector>

namespace vks::spirv {
// A compute kernel by its file name (raster.comp, ...): the module loaded at
// start-up from a --shaders folder if there is one, else the embedded one.
std::span<const uint32_t> compute(const std::string& file);
// Replaces the embedded module of `file` for the rest of the process.
void use_runtime(const std::string& file, std::vector<uint32_t> words);

// Every embedded module with a file name (raster.comp.spv, ...).
std::vector<std::pair<std::string, std::span<const uint32_t>>> all();
std::span<const uint32_t> raster();
std::span<const uint32_t> raster_lines();
std::span<const uint32_t> raster_points();
std::span<const uint32_t> light_corners();
std::span<const uint32_t> hemicube_sum();
std::span<const uint32_t> classify();
std::span<const uint32_t> shade();
std::span<const uint32_t> tiles();
std::span<const uint32_t> shadow_tiles();
std::span<const uint32_t> peer_vert();
std::span<const uint32_t> baseline_vert();
std::span<const uint32_t> baseline_shadow_vert();
std::span<const uint32_t> baseline_frag();
std::span<const uint32_t> points_baseline_vert();
std::span<const uint32_t> points_baseline_frag();
std::span<const uint32_t> peer_frag();
}  // namespace vks::spirv

#include "vk/spirv.h"

#include <map>
#include <stdexcept>

namespace vks::spirv {
namespace {
// Each .inc is glslangValidator's "-x" output: the words as a comma-separated list.
const uint32_t raster_words[] = {
#include "raster.comp.inc"
};
const uint32_t raster_lines_words[] = {
#include "raster_lines.comp.inc"
};
const uint32_t raster_points_words[] = {
#include "raster_points.comp.inc"
};
const uint32_t hemicube_sum_words[] = {
#include "hemicube_sum.comp.inc"
};
const uint32_t light_corners_words[] = {
#include "light_corners.comp.inc"
};
const uint32_t classify_words[] = {
#include "classify.comp.inc"
};
const uint32_t shade_words[] = {
#include "shade.comp.inc"
};
const uint32_t tiles_words[] = {
#include "tiles.comp.inc"
};
const uint32_t shadow_tiles_words[] = {
#include "shadow_tiles.comp.inc"
};
const uint32_t baseline_vert_words[] = {
#include "baseline.vert.inc"
};
const uint32_t baseline_shadow_vert_words[] = {
#include "baseline_shadow.vert.inc"
};
const uint32_t baseline_frag_words[] = {
#include "baseline.frag.inc"
};
const uint32_t points_baseline_vert_words[] = {
#include "points_baseline.vert.inc"
};
const uint32_t points_baseline_frag_words[] = {
#include "points_baseline.frag.inc"
};
const uint32_t peer_vert_words[] = {
#include "peer.vert.inc"
};
const uint32_t peer_frag_words[] = {
#include "peer.frag.inc"
};
std::map<std::string, std::vector<uint32_t>>& runtime() {
  static std::map<std::string, std::vector<uint32_t>> modules;
  return modules;
}
}  // namespace

void use_runtime(const std::string& file, std::vector<uint32_t> words) { runtime()[file] = std::move(words); }

std::span<const uint32_t> compute(const std::string& file) {
  if (auto it = runtime().find(file); it != runtime().end()) return it->second;
  for (auto& [name, words] : all())
    if (name == file + ".spv") return words;
  throw std::logic_error("no kernel " + file);
}

std::span<const uint32_t> raster() { return raster_words; }
std::span<const uint32_t> raster_lines() { return raster_lines_words; }
std::span<const uint32_t> raster_points() { return raster_points_words; }
std::span<const uint32_t> hemicube_sum() { return hemicube_sum_words; }
std::span<const uint32_t> light_corners() { return light_corners_words; }
std::span<const uint32_t> classify() { return classify_words; }
std::span<const uint32_t> shade() { return shade_words; }
std::span<const uint32_t> tiles() { return tiles_words; }
std::span<const uint32_t> shadow_tiles() { return shadow_tiles_words; }
std::span<const uint32_t> baseline_vert() { return baseline_vert_words; }
std::span<const uint32_t> baseline_shadow_vert() { return baseline_shadow_vert_words; }
std::span<const uint32_t> baseline_frag() { return baseline_frag_words; }
std::span<const uint32_t> points_baseline_vert() { return points_baseline_vert_words; }
std::span<const uint32_t> points_baseline_frag() { return points_baseline_frag_words; }
std::span<const uint32_t> peer_vert() { return peer_vert_words; }
std::span<const uint32_t> peer_frag() { return peer_frag_words; }
std::vector<std::pair<std::string, std::span<const uint32_t>>> all() {
  return {{"raster.comp.spv", raster()},
          {"raster_lines.comp.spv", raster_lines()},
          {"raster_points.comp.spv", raster_points()},
          {"light_corners.comp.spv", light_corners()},
          {"hemicube_sum.comp.spv", hemicube_sum()},
          {"classify.comp.spv", classify()},
          {"shade.comp.spv", shade()},
          {"tiles.comp.spv", tiles()},
          {"shadow_tiles.comp.spv", shadow_tiles()},
          {"peer.vert.spv", peer_vert()},
          {"peer.frag.spv", peer_frag()},
          {"baseline.vert.spv", baseline_vert()},
          {"baseline_shadow.vert.spv", baseline_shadow_vert()},
          {"baseline.frag.spv", baseline_frag()},
          {"points_baseline.vert.spv", points_baseline_vert()},
          {"points_baseline.frag.spv", points_baseline_frag()}};
}
}  // namespace vks::spirv

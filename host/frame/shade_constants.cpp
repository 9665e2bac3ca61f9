// What shade.comp is specialized for, from a frame (frame.h): its maps and the
// constants in constant_id order.
#include <algorithm>
#include <stdexcept>

#include "frame/frame.h"

namespace vks {

uint map_features(const Frame& f) {
  uint features = 0;
  for (const Material& m : f.materials) {
    if (m.texture != 0) features |= SHADE_FEATURE_TEXTURE;
    if (m.texture != 0 && f.textures[m.texture - 1].max_aniso > 1) features |= SHADE_FEATURE_ANISO;
    if (m.procedural != PROC_NONE) features |= (1u << m.procedural) << SHADE_FEATURE_PROC_SHIFT;
    if (m.bump != 0) features |= SHADE_FEATURE_BUMP;
  }
  return features == 0 ? 0 : features | SHADE_FEATURE_MAPS;
}

// SHADE_FEATURE_ONE_MATERIAL, or the count of materials the kernels cache:
// only where an invocation shades many pixels (`passes` > 1, a CPU device),
// which repays the loads and the registers the cache holds.
uint materials_constant(const Frame& f, uint passes) {
  if (f.shared_material != kNoMaterial) return SHADE_FEATURE_ONE_MATERIAL;
  if (passes <= 1 || f.materials.size() > MATERIAL_CACHE_MAX) return 0u;
  return uint(f.materials.size()) << SHADE_FEATURE_MATERIALS_SHIFT;
}

std::vector<uint32_t> shade_constants(const Frame& f, const LightGroups& g, uint outputs, uint passes) {
  const bool phong =
      std::any_of(f.shade.begin(), f.shade.end(), [](const TriShade& t) { return t.shading == SHADING_PHONG; });
  const uint features = (f.shadow_maps.empty() ? 0u : SHADE_FEATURE_SHADOWS) | map_features(f) |
                        (phong ? SHADE_FEATURE_PHONG : 0u) | (has_corners(f) ? SHADE_FEATURE_CORNERS : 0u) |
                        (f.vertex_od ? SHADE_FEATURE_VERTEX_OD : 0u) | (f.points.empty() ? 0u : SHADE_FEATURE_POINTS) |
                        materials_constant(f, passes);
  const uint pcf = f.shadow_maps.empty() ? 0u : f.shadow_maps[0].pcf;  // one for all maps (shadow.h)
  for (const ShadowMap& m : f.shadow_maps)
    if (m.pcf != pcf) throw std::logic_error("shadow maps of one frame with different pcf radii");
  std::vector<uint32_t> constants{features, outputs};
  for (uint32_t c : light_group_constants(g)) constants.push_back(c);
  constants.push_back(pcf);
  constants.push_back(passes);
  return constants;
}

}  // namespace vks

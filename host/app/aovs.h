// The extra outputs of `vkscan render --aov NAME=FILE`: depth, ids, objects, the linear
// color, normals, albedo, and a light's shadow map; .pfm keeps the numbers,
// .png makes them viewable. They are written from the library API's images.
#pragma once
#include <string>
#include <vector>

#include "vkscan/vkscan.h"

namespace vks {

// Throws std::invalid_argument for an unknown NAME.
void check_aov_name(const std::string& name, const std::string& path);

// The API's AOV bit that the --aov NAME needs.
unsigned aov_bit(const std::string& name);

// The light index "shadow" (the first light that casts shadows) or
// "shadow:N" (light N of the frame's lights) names; throws
// std::invalid_argument if that light has no shadow maps.
size_t shadow_light(const std::string& name, const std::string& path, const std::vector<vkscan::ShadowMaps>& maps);

// The picture: a .png of the 8-bit sRGB image, or an .exr of the linear color
// times the exposure (HDR: no tone map, no clamp).
void write_image(const std::string& path, const vkscan::Images& images);

void write_aov(const std::string& name, const std::string& path, const vkscan::Images& images);

}  // namespace vks

// The extra outputs of `vkscan render --aov NAME=FILE`: depth, ids, objects, the linear
// color, normals, albedo, and a light's shadow map; .pfm keeps the numbers,
// .png makes them viewable.
#pragma once
#include <string>

#include "frame/frame.h"

namespace vks {

// Throws std::invalid_argument for an unknown NAME.
void check_aov_name(const std::string& name, const std::string& path);

// The light index "shadow" (the first light that casts shadows) or
// "shadow:N" (light N of the scene's list) names; throws
// std::invalid_argument if that light has no shadow map in `frame`.
size_t shadow_light(const std::string& name, const std::string& path, const Frame& frame);

// The picture: a .png of the 8-bit sRGB image, or an .exr of the linear color
// times the exposure (HDR: no tone map, no clamp).
void write_image(const std::string& path, const FrameImages& images, float exposure);

// `meshes`: the frame's, for the object AOV (1 + the index of the mesh a
// pixel shows, in scene order; 0 for the background).
void write_aov(const std::string& name, const std::string& path, const Frame& frame, const FrameImages& images,
               const std::vector<Mesh>& meshes);

}  // namespace vks

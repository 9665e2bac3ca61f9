// From a scene and what a caller overrides to the settings of one frame: the
// image size, the camera (the scene's, part by part replaced), the render
// switches and the lights. The library API and every command build frames
// through these, so that a flag and an API setting mean the same.
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "frame/frame.h"
#include "scene/scene.h"

namespace vks {

// What replaces the scene file's own settings; unset parts keep the scene's.
struct FrameOverrides {
  std::optional<int> width, height;
  CameraSpec camera;
  std::string camera_name;  // one of the scene's named cameras (glTF), by name or index
  std::optional<Shading> shading;
  std::optional<Cull> cull;
  std::optional<float> exposure;  // in stops
  std::optional<uint> tonemap;
  std::optional<Wireframe> wireframe;
  std::optional<bool> shadows;
  std::optional<int> max_anisotropy;  // the texture filter
  std::optional<glm::vec3> line_color;
  std::optional<int> line_width;
  std::optional<int> point_size;
  std::optional<uint> point_shape;  // POINT_*
};

// Throws std::invalid_argument for a width or height given and not positive.
void check_size_flags(const FrameOverrides& o);

// The camera: a default that frames `framing` (null: `bounds`), overridden
// part by part by the scene's camera and then by `flags`, near and far fitted
// to `bounds` where not given. Throws std::invalid_argument.
Camera resolve_camera(const CameraSpec& scene, const CameraSpec& flags, const Bounds& bounds, double aspect,
                      const Bounds* framing = nullptr);

// The frame settings the overrides and the scene describe (overrides win).
FrameSettings frame_settings(const FrameOverrides& o, const Scene& scene);
// The same with the scene's world_bounds() already at hand (a render loop
// computes them once a frame: they transform every vertex).
FrameSettings frame_settings(const FrameOverrides& o, const Scene& scene, const Bounds& bounds);

class Gpu;
// The largest image side: the device's, or the CPU reference's 16384.
int device_limit(const Gpu* gpu);
void check_size(const FrameSettings& s, int limit);
// Textures as the device would take them (no side beyond its limit, all
// texels within one storage buffer binding); throws std::runtime_error.
void check_textures(const Scene& scene, const Frame& f, const Gpu* gpu);

}  // namespace vks

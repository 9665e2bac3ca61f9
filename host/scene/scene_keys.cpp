#include "scene/scene_keys.h"

#include <stdexcept>
#include <string>

namespace vks {

const std::vector<SceneSection>& scene_sections() {
  static const std::vector<SceneSection> sections = {
      {"scene", {"camera", "image", "render", "materials", "lights", "objects", "radiosity", "animation"}},
      {"camera", {"eye", "target", "up", "projection", "fovy", "window", "near", "far"}},
      {"image", {"width", "height", "background"}},
      {"render",
       {"shading", "cull", "exposure", "tonemap", "wireframe", "line_color", "line_width", "point_size", "point_shape",
        "shadows", "shadow_resolution", "shadow_bias", "shadow_pcf", "texture_filter"}},
      {"material",
       {"ka", "kd", "ks", "Od", "Os", "Oe", "two_sided", "emission", "reflectance", "texture", "bump", "procedural",
        "uv_scale"}},
      {"map", {"map", "address", "scale"}},
      {"procedural", {"type", "scale", "color", "turbulence"}},
      {"light", {"type", "intensity", "direction", "position", "attenuation", "spread", "concentration", "shadows"}},
      {"object",
       {"mesh", "prototype", "polygons", "radiosity_mesh", "material", "shading", "cull", "name", "deform", "transform",
        "crease_angle", "radius", "height", "radii", "size", "segments", "caps"}},
      {"transform", {"scale", "rotate", "translate", "matrix"}},
      {"rotate", {"axis", "degrees"}},
      {"deform", {"twist", "taper", "bend"}},
      {"radiosity_mesh", {"positions", "colors", "triangles"}},
      {"animation", {"name", "fps", "frames", "tracks"}},
      {"track", {"camera", "object", "light", "property", "interpolation", "keys"}},
      {"key", {"time", "value"}},
      {"radiosity", {"max_patch_area", "hemicube", "hemicube_points", "solver", "form_factors", "tolerance"}},
  };
  return sections;
}

const SceneSection& scene_section(std::string_view name) {
  for (const SceneSection& s : scene_sections())
    if (s.name == name) return s;
  throw std::logic_error("no scene section '" + std::string(name) + "'");
}

}  // namespace vks

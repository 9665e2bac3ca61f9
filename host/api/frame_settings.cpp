#include "api/frame_settings.h"

#include <cmath>
#include <stdexcept>

#include "vk/gpu.h"

namespace vks {
namespace {

constexpr int kCpuMaxDimension = 16384;  // the CPU reference's limit per side

// --camera NAME or INDEX among the cameras the scene's file brings.
CameraSpec named_camera(const Scene& scene, const std::string& name) {
  for (const NamedCamera& c : scene.cameras)
    if (c.name == name) return c.spec;
  if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos && name.size() < 9 &&
      std::stoul(name) < scene.cameras.size())
    return scene.cameras[std::stoul(name)].spec;
  std::string list;
  for (size_t i = 0; i < scene.cameras.size(); ++i)
    list +=
        (i ? ", " : "") + std::to_string(i) + (scene.cameras[i].name.empty() ? "" : " '" + scene.cameras[i].name + "'");
  throw std::invalid_argument(
      "--camera " + name + ": " +
      (list.empty() ? "the scene brings no cameras" : "not one of the scene's cameras (" + list + ")"));
}

}  // namespace

Camera resolve_camera(const CameraSpec& scene, const CameraSpec& flags, const Bounds& bounds, double aspect,
                      const Bounds* framing) {
  CameraSpec o = scene;  // the command line's parts override the scene's
  auto take = [](auto& to, const auto& from) {
    if (from) to = from;
  };
  take(o.eye, flags.eye), take(o.target, flags.target), take(o.up, flags.up);
  take(o.projection, flags.projection), take(o.fovy, flags.fovy), take(o.window, flags.window);
  take(o.near, flags.near), take(o.far, flags.far);
  if (o.fovy && !(*o.fovy > 0.0f && *o.fovy < 180.0f))
    throw std::invalid_argument("--fovy " + std::to_string(*o.fovy) + ": must lie in (0, 180)");
  const Bounds& framed = framing ? *framing : bounds;
  Camera c = frame_bounds(framed, aspect, o.fovy.value_or(45.0f));
  if (o.eye) c.eye = *o.eye;
  if (o.target) c.target = *o.target;
  if (o.up) c.up = *o.up;
  if (o.projection) c.projection = *o.projection;
  if (c.projection == Projection::parallel) {
    // The default window shows the whole box at the image's aspect.
    float r = glm::length(framed.hi - framed.lo) * 0.55f;
    c.window = o.window.value_or(aspect >= 1 ? glm::vec2(2 * r * aspect, 2 * r) : glm::vec2(2 * r, 2 * r / aspect));
  }
  if ((o.eye || o.target || framing) && !(o.near && o.far)) {
    // Fit near and far to the box as seen from the actual eye.
    glm::vec3 center = (bounds.lo + bounds.hi) * 0.5f;
    float r = glm::length(bounds.hi - bounds.lo) * 0.5f;
    glm::vec3 dir = c.target - c.eye;
    float d = glm::length(dir) > 0 ? glm::dot(center - c.eye, glm::normalize(dir)) : 0.0f;
    c.far = std::max(d + r * 1.1f, r * 1e-2f);
    c.near = std::max(d - r * 1.1f, c.far * 1e-4f);
  }
  if (o.near) c.near = *o.near;
  if (o.far) c.far = *o.far;
  validate(c);
  return c;
}

void check_size(const FrameSettings& s, int limit) {
  if (s.width > limit || s.height > limit)
    throw std::invalid_argument("--width/--height " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                                ": the device allows at most " + std::to_string(limit) + " per side");
}

// Textures as the device would take them: no side beyond its maxImageDimension2D
// (like an image), and every texel within one storage buffer binding.
void check_textures(const Scene& scene, const Frame& f, const Gpu* gpu) {
  const TextureSet& t = *scene.textures;
  const int limit = device_limit(gpu);
  for (size_t i = 0; i < t.infos.size(); ++i)
    if (int(t.infos[i].width) > limit || int(t.infos[i].height) > limit)
      throw std::runtime_error(t.names[i] + ": the texture is " + std::to_string(t.infos[i].width) + " x " +
                               std::to_string(t.infos[i].height) + " texels; the device allows at most " +
                               std::to_string(limit) + " per side");
  const uint64_t bytes = f.texels ? f.texels->size() * sizeof(uint32_t) : 0;
  if (gpu && bytes > gpu->max_storage_buffer_range())
    throw std::runtime_error(scene.path + ": the textures need " + std::to_string(bytes >> 20) +
                             " MiB, more than the device's largest storage buffer (" +
                             std::to_string(gpu->max_storage_buffer_range() >> 20) + " MiB)");
}

int device_limit(const Gpu* gpu) { return gpu ? int(gpu->max_image_dimension()) : kCpuMaxDimension; }

FrameSettings frame_settings(const FrameOverrides& o, const Scene& scene) {
  return frame_settings(o, scene, world_bounds(scene.meshes));
}

void check_size_flags(const FrameOverrides& o) {
  if ((o.width && *o.width <= 0) || (o.height && *o.height <= 0))
    throw std::invalid_argument("--width/--height must be positive (got " + std::to_string(o.width.value_or(1)) +
                                " x " + std::to_string(o.height.value_or(1)) + ")");
}

FrameSettings frame_settings(const FrameOverrides& o, const Scene& scene, const Bounds& bounds) {
  check_size_flags(o);
  FrameSettings settings;
  settings.width = o.width.value_or(scene.width);
  settings.height = o.height.value_or(scene.height);
  settings.cull = o.cull.value_or(scene.cull);
  settings.background = scene.background;
  settings.shading = o.shading.value_or(scene.shading);
  settings.force_shading = o.shading.has_value();
  settings.exposure = std::exp2(o.exposure.value_or(scene.exposure));
  settings.tonemap = o.tonemap.value_or(scene.tonemap);
  settings.wireframe = o.wireframe.value_or(scene.wireframe);
  settings.shadows = scene.shadows;
  if (o.shadows) settings.shadows.enabled = *o.shadows;
  settings.line_color = o.line_color.value_or(scene.line_color);
  settings.line_width = o.line_width.value_or(scene.line_width);
  settings.point_size = o.point_size.value_or(scene.point_size);
  settings.point_shape = o.point_shape.value_or(scene.point_shape);
  settings.camera =
      resolve_camera(o.camera_name.empty() ? scene.camera : named_camera(scene, o.camera_name), o.camera, bounds,
                     double(settings.width) / double(settings.height), scene.framing ? &*scene.framing : nullptr);
  settings.materials.clear();
  for (auto& d : scene.materials) settings.materials.push_back(d.m);
  settings.lights = scene.headlight ? headlight(settings.camera) : scene.lights;
  settings.textures = scene.textures;
  settings.max_anisotropy = o.max_anisotropy.value_or(scene.max_anisotropy);
  return settings;
}

}  // namespace vks

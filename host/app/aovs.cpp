#include "app/aovs.h"

#include <stdexcept>

#include "util/image_io.h"

namespace vks {
namespace {

// Bytes without the sRGB curve: a normal map stores the numbers themselves.
uint32_t pack_unorm8(glm::vec3 c) {
  glm::uvec3 b = glm::uvec3(glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f);
  return b.x | (b.y << 8) | (b.z << 16) | (255u << 24);
}

// A light's shadow maps side by side (a point light's six cube faces in the
// order +x -x +y -y +z -z), each texel its reversed depth: 1 at the light's
// near plane, 0 where nothing was drawn.
void write_shadow(const std::string& name, const std::string& path, const Frame& f, const FrameImages& im) {
  const Light& l = f.lights[shadow_light(name, path, f)];
  const int size = int(f.shadow_maps[l.shadow_map - 1].size), count = int(l.shadow_maps), w = size * count;
  std::vector<float> v(size_t(w) * size);
  for (int k = 0; k < count; ++k) {
    const ShadowMap& m = f.shadow_maps[l.shadow_map - 1 + k];
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        v[size_t(y) * w + k * size + x] = key_depth(im.shadow_texels[m.offset + y * size + x]);
  }
  if (file_extension(path) == ".pfm") return write_pfm(path, w, size, 1, v);
  if (file_extension(path) == ".exr") return write_exr(path, w, size, 1, v);
  std::vector<uint32_t> rgba(v.size());
  for (size_t p = 0; p < v.size(); ++p) rgba[p] = pack_unorm8(glm::vec3(v[p]));
  write_png(path, w, size, rgba);
}

}  // namespace

void check_aov_name(const std::string& name, const std::string& path) {
  static const char* names[] = {"depth", "ids", "object", "color", "normal", "albedo"};
  for (const char* n : names)
    if (name == n) return;
  if (name == "shadow" || (name.rfind("shadow:", 0) == 0 && name.size() > 7 &&
                           name.find_first_not_of("0123456789", 7) == std::string::npos))
    return;
  throw std::invalid_argument("--aov " + name + "=" + path +
                              ": unknown AOV (depth, ids, object, color, normal, albedo, shadow, shadow:LIGHT)");
}

size_t shadow_light(const std::string& name, const std::string& path, const Frame& f) {
  const std::string flag = "--aov " + name + "=" + path + ": ";
  if (name == "shadow") {
    for (size_t i = 0; i < f.lights.size(); ++i)
      if (f.lights[i].shadow_map != 0) return i;
    throw std::invalid_argument(flag + "no light casts shadows (shadows off, or only ambient lights)");
  }
  const size_t i = std::stoul(name.substr(7));
  if (i >= f.lights.size())
    throw std::invalid_argument(flag + "the scene has " + std::to_string(f.lights.size()) + " lights (0 to " +
                                std::to_string(int(f.lights.size()) - 1) + ")");
  if (f.lights[i].shadow_map == 0)
    throw std::invalid_argument(flag + "light " + std::to_string(i) + " casts no shadows");
  return i;
}

void write_image(const std::string& path, const FrameImages& im, float exposure) {
  if (file_extension(path) != ".exr") return write_png(path, im.width, im.height, im.rgba8);
  std::vector<float> v(im.color.size() * 3);
  for (size_t p = 0; p < im.color.size(); ++p)
    for (int k = 0; k < 3; ++k) v[p * 3 + k] = im.color[p][k] * exposure;
  write_exr(path, im.width, im.height, 3, v);
}

void write_aov(const std::string& name, const std::string& path, const Frame& f, const FrameImages& im,
               const std::vector<Mesh>& meshes) {
  if (name.rfind("shadow", 0) == 0) return write_shadow(name, path, f, im);
  const size_t n = im.zbuf.size();
  std::vector<float> v;
  int channels = 1;
  if (name == "object") {
    const std::vector<uint32_t> first = object_first_ids(meshes);
    v.resize(n);
    for (size_t p = 0; p < n; ++p) v[p] = float(object_of(first, key_id(im.zbuf[p])));
  } else if (name == "depth" || name == "ids") {
    v.resize(n);
    for (size_t p = 0; p < n; ++p) v[p] = name == "depth" ? key_depth(im.zbuf[p]) : float(key_id(im.zbuf[p]));
  } else {  // color: linear RGB before the tone map; normal: WC xyz; albedo: Od
    channels = 3;
    v.resize(n * 3);
    for (size_t p = 0; p < n; ++p) {
      const AovTexel& a = name == "color" ? AovTexel{} : im.aovs[p];
      glm::vec3 c = name == "color"    ? glm::vec3(im.color[p])
                    : name == "normal" ? glm::vec3(a.nx, a.ny, a.nz)
                                       : glm::vec3(a.ar, a.ag, a.ab);
      for (int k = 0; k < 3; ++k) v[p * 3 + k] = c[k];
    }
  }
  if (file_extension(path) == ".pfm") return write_pfm(path, im.width, im.height, channels, v);
  if (file_extension(path) == ".exr") return write_exr(path, im.width, im.height, channels, v);
  // A PNG for a human view: depth and ids scaled to the largest value, normals
  // mapped from [-1, 1] to [0, 1].
  if (name == "normal")
    for (float& x : v) x = x * 0.5f + 0.5f;
  float top = 0;
  for (float x : v) top = std::max(top, x);
  std::vector<uint32_t> rgba(n);
  for (size_t p = 0; p < n; ++p) {
    glm::vec3 c =
        channels == 3 ? glm::vec3(v[p * 3], v[p * 3 + 1], v[p * 3 + 2]) : glm::vec3(top > 0 ? v[p] / top : 0.0f);
    rgba[p] = name == "normal" ? pack_unorm8(c) : pack_srgb8(c);
  }
  write_png(path, im.width, im.height, rgba);
}

}  // namespace vks

#include "app/aovs.h"

#include <algorithm>
#include <stdexcept>

#include "frame/frame.h"
#include "util/image_io.h"

namespace vks {
namespace {

// Bytes without the sRGB curve: a normal map stores the numbers themselves.
uint32_t pack_unorm8(glm::vec3 c) {
  glm::uvec3 b = glm::uvec3(glm::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f);
  return b.x | (b.y << 8) | (b.z << 16) | (255u << 24);
}

// One or three floats per pixel to the file `path` names. A PNG is for a
// human view: depth and ids scaled to the largest value, normals mapped from
// [-1, 1] to [0, 1].
void write_floats(const std::string& name, const std::string& path, int w, int h, int channels, std::vector<float> v) {
  if (file_extension(path) == ".pfm") return write_pfm(path, w, h, channels, v);
  if (file_extension(path) == ".exr") return write_exr(path, w, h, channels, v);
  if (name == "normal")
    for (float& x : v) x = x * 0.5f + 0.5f;
  const float top = name == "shadow" || v.empty() ? 1.0f : *std::max_element(v.begin(), v.end());
  std::vector<uint32_t> rgba(size_t(w) * size_t(h));
  for (size_t p = 0; p < rgba.size(); ++p) {
    glm::vec3 c =
        channels == 3 ? glm::vec3(v[p * 3], v[p * 3 + 1], v[p * 3 + 2]) : glm::vec3(top > 0 ? v[p] / top : 0.0f);
    rgba[p] = name == "normal" || name == "shadow" ? pack_unorm8(c) : pack_srgb8(c);
  }
  write_png(path, w, h, rgba);
}

template <class Values>
std::vector<float> as_floats(const Values& v) {
  return std::vector<float>(v.begin(), v.end());
}

}  // namespace

void check_aov_name(const std::string& name, const std::string& path) {
  static const char* names[] = {"depth", "ids", "object", "color", "normal", "albedo", "motion"};
  for (const char* n : names)
    if (name == n) return;
  if (name == "shadow" || (name.rfind("shadow:", 0) == 0 && name.size() > 7 &&
                           name.find_first_not_of("0123456789", 7) == std::string::npos))
    return;
  throw std::invalid_argument(
      "--aov " + name + "=" + path +
      ": unknown AOV (depth, ids, object, color, normal, albedo, motion, shadow, shadow:LIGHT)");
}

unsigned aov_bit(const std::string& name) {
  if (name.rfind("shadow", 0) == 0) return vkscan::kShadow;
  if (name == "color") return vkscan::kLinear;  // the CLI's color AOV is the linear color
  return vkscan::aov_named(name);
}

size_t shadow_light(const std::string& name, const std::string& path, const std::vector<vkscan::ShadowMaps>& maps) {
  const std::string flag = "--aov " + name + "=" + path + ": ";
  if (name == "shadow") {
    for (size_t i = 0; i < maps.size(); ++i)
      if (!maps[i].depth.empty()) return i;
    throw std::invalid_argument(flag + "no light casts shadows (shadows off, or only ambient lights)");
  }
  const size_t i = std::stoul(name.substr(7));
  if (i >= maps.size())
    throw std::invalid_argument(flag + "the scene has " + std::to_string(maps.size()) + " lights (0 to " +
                                std::to_string(int(maps.size()) - 1) + ")");
  if (maps[i].depth.empty()) throw std::invalid_argument(flag + "light " + std::to_string(i) + " casts no shadows");
  return i;
}

void write_image(const std::string& path, const vkscan::Images& im) {
  if (file_extension(path) != ".exr") return write_png(path, im.width, im.height, im.color.data());
  std::vector<float> v(im.linear.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(im.linear[i] * im.exposure);
  write_exr(path, im.width, im.height, 3, v);
}

void write_aov(const std::string& name, const std::string& path, const vkscan::Images& im) {
  const int w = im.width, h = im.height;
  if (name.rfind("shadow", 0) == 0) {
    const vkscan::ShadowMaps& m = im.shadow_maps[shadow_light(name, path, im.shadow_maps)];
    return write_floats("shadow", path, m.width, m.height, 1, m.depth);
  }
  if (name == "object") return write_floats(name, path, w, h, 1, as_floats(im.object));
  if (name == "ids") return write_floats(name, path, w, h, 1, as_floats(im.ids));
  if (name == "depth") return write_floats(name, path, w, h, 1, as_floats(im.depth));
  if (name == "motion") {  // (dx, dy, 0): three channels, as PFM and EXR viewers show them
    std::vector<float> v(size_t(w) * size_t(h) * 3, 0.0f);
    for (size_t p = 0; p < size_t(w) * size_t(h); ++p) v[3 * p] = im.motion[2 * p], v[3 * p + 1] = im.motion[2 * p + 1];
    return write_floats(name, path, w, h, 3, v);
  }
  // color: linear RGB before the tone map; normal: WC xyz; albedo: Od
  write_floats(name, path, w, h, 3, as_floats(name == "color" ? im.linear : name == "normal" ? im.normal : im.albedo));
}

}  // namespace vks

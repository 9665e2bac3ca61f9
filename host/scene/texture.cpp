#include "scene/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/packing.hpp>

#include <stb/stb_image.h>

namespace vks {
namespace {

// The weights with which source texels [first, first + count) make up
// destination texel j when n texels shrink to m: their overlaps with the
// interval [j n / m, (j + 1) n / m], divided by its length.
struct Taps {
  int first;
  std::vector<float> w;
};

std::vector<Taps> box_taps(int n, int m) {
  std::vector<Taps> taps(m);
  const double step = double(n) / m;
  for (int j = 0; j < m; ++j) {
    double lo = j * step, hi = (j + 1) * step;
    taps[j].first = int(std::floor(lo));
    for (int i = taps[j].first; i < n && i < hi; ++i)
      taps[j].w.push_back(float((std::min(hi, i + 1.0) - std::max(lo, double(i))) / step));
  }
  return taps;
}

std::vector<glm::vec4> shrink(const std::vector<glm::vec4>& src, int w, int h, int nw, int nh) {
  std::vector<Taps> tx = box_taps(w, nw), ty = box_taps(h, nh);
  std::vector<glm::vec4> rows(size_t(nw) * h), out(size_t(nw) * nh);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < nw; ++x) {
      glm::vec4 s(0.0f);
      for (size_t k = 0; k < tx[x].w.size(); ++k) s += tx[x].w[k] * src[size_t(y) * w + tx[x].first + k];
      rows[size_t(y) * nw + x] = s;
    }
  for (int y = 0; y < nh; ++y)
    for (int x = 0; x < nw; ++x) {
      glm::vec4 s(0.0f);
      for (size_t k = 0; k < ty[y].w.size(); ++k) s += ty[y].w[k] * rows[(ty[y].first + k) * nw + x];
      out[size_t(y) * nw + x] = s;
    }
  return out;
}

}  // namespace

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

std::vector<std::vector<glm::vec4>> mip_chain(int width, int height, std::vector<glm::vec4> level0) {
  std::vector<std::vector<glm::vec4>> levels;
  levels.push_back(std::move(level0));
  int w = width, h = height;
  while (w > 1 || h > 1) {
    int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    levels.push_back(shrink(levels.back(), w, h, nw, nh));
    w = nw, h = nh;
  }
  return levels;
}

uint32_t add_texture(TextureSet& set, int width, int height, const std::vector<glm::vec4>& linear, TextureKind kind,
                     uint address, const std::string& name) {
  if (width > kMaxTextureSide || height > kMaxTextureSide)
    throw std::runtime_error(name + ": the texture is " + std::to_string(width) + " x " + std::to_string(height) +
                             " texels; at most " + std::to_string(kMaxTextureSide) + " per side are allowed");
  TextureInfo info{};
  info.width = uint(width), info.height = uint(height);
  info.address = address;
  info.format = kind == TextureKind::height ? TEX_FORMAT_R32F : TEX_FORMAT_RGBA16F;
  info.max_aniso = 1;
  auto levels = mip_chain(width, height, linear);
  info.levels = uint(levels.size());
  const uint64_t per_texel = kind == TextureKind::height ? 1 : 2;
  uint64_t total = set.texels.size();
  for (auto& l : levels) total += l.size() * per_texel;
  if (total > 0xffffffffull) throw std::runtime_error(name + ": the scene's textures exceed 16 GiB of texels");
  for (size_t l = 0; l < levels.size(); ++l) {
    info.level_offset[l] = uint(set.texels.size());
    for (const glm::vec4& t : levels[l]) {
      if (kind == TextureKind::height) {
        float v = t.x;
        uint32_t u;
        std::memcpy(&u, &v, 4);
        set.texels.push_back(u);
      } else {
        set.texels.push_back(glm::packHalf2x16({t.x, t.y}));
        set.texels.push_back(glm::packHalf2x16({t.z, t.w}));
      }
    }
  }
  // Every texture starts at an even word: the kernels fetch texel words in pairs.
  if (set.texels.size() % 2) set.texels.push_back(0);
  set.infos.push_back(info);
  set.names.push_back(name);
  return uint32_t(set.infos.size());
}

uint32_t find_texture(const TextureSet& set, const std::string& name, TextureKind kind, uint address) {
  const uint format = kind == TextureKind::height ? TEX_FORMAT_R32F : TEX_FORMAT_RGBA16F;
  for (size_t i = 0; i < set.names.size(); ++i)
    if (set.names[i] == name && set.infos[i].format == format && set.infos[i].address == address)
      return uint32_t(i + 1);
  return 0;
}

uint32_t add_texture(TextureSet& set, const std::string& path, TextureKind kind, uint address) {
  if (uint32_t found = find_texture(set, path, kind, address)) return found;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the texture file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* file = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = int(std::min<size_t>(bytes.size(), INT32_MAX));
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(file, size, &w, &h, &channels))
    throw std::runtime_error(path + ": cannot decode the image (" + stbi_failure_reason() + ")");
  if (w > kMaxTextureSide || h > kMaxTextureSide)  // before decoding a huge image
    throw std::runtime_error(path + ": the texture is " + std::to_string(w) + " x " + std::to_string(h) +
                             " texels; at most " + std::to_string(kMaxTextureSide) + " per side are allowed");
  const bool wide = stbi_is_16_bit_from_memory(file, size);
  const float top = wide ? 65535.0f : 255.0f;
  void* data = wide ? static_cast<void*>(stbi_load_16_from_memory(file, size, &w, &h, &channels, 4))
                    : static_cast<void*>(stbi_load_from_memory(file, size, &w, &h, &channels, 4));
  if (!data) throw std::runtime_error(path + ": cannot decode the image (" + stbi_failure_reason() + ")");
  std::vector<glm::vec4> linear(size_t(w) * h);
  for (size_t i = 0; i < linear.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      float v =
          (wide ? float(static_cast<uint16_t*>(data)[4 * i + k]) : float(static_cast<uint8_t*>(data)[4 * i + k])) / top;
      linear[i][k] = kind == TextureKind::color && k < 3 ? srgb_to_linear(v) : v;
    }
  stbi_image_free(data);
  return add_texture(set, w, h, linear, kind, address, path);
}

}  // namespace vks

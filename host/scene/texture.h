// Texture maps on the host (textbook 18.4): images decoded by stb_image, base
// colors taken from sRGB to linear, box-filtered mip chains, and one texel
// buffer for every texture of a scene.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shaders/shared/texture.h"

namespace vks {

enum class TextureKind { color, height };  // sRGB base color, or linear height (first channel)

struct TextureSet {
  std::vector<TextureInfo> infos;
  std::vector<uint32_t> texels;    // every level of every texture, TEX_FORMAT_* packed, each from an even word
  std::vector<std::string> names;  // what each was loaded from (a file), so that each loads once
};

// The largest side vkscan's texture records hold (and most devices' maxImageDimension2D).
constexpr int kMaxTextureSide = 1 << (TEX_MAX_LEVELS - 1);

// Loads the image at `path` as a texture (once per path, kind and address
// mode) and returns 1 + its index. Throws std::runtime_error "PATH: why".
uint32_t add_texture(TextureSet& set, const std::string& path, TextureKind kind, uint address);

// Adds an image already in memory (linear RGBA, row 0 at the top).
uint32_t add_texture(TextureSet& set, int width, int height, const std::vector<glm::vec4>& linear, TextureKind kind,
                     uint address, const std::string& name);

// 1 + the index of a texture already added under that name, kind and address mode, or 0.
uint32_t find_texture(const TextureSet& set, const std::string& name, TextureKind kind, uint address);

// The mip chain of an image, each level the exact area average of the one
// above it (a box filter whose footprint is a texel of the smaller level, so
// that odd sizes weigh the shared texels by their overlap).
std::vector<std::vector<glm::vec4>> mip_chain(int width, int height, std::vector<glm::vec4> level0);

// The sRGB transfer curve's inverse (IEC 61966-2-1), for 8-bit values.
float srgb_to_linear(float c);

}  // namespace vks

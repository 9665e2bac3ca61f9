// The kernels read the shared structs from texel buffers through decoders
// that name the field of every word (shaders/shared/shade_words.h, raster.h).
// They compile as C++ too: each struct's bytes, every word distinct, decoded
// must give the struct back field by field, so that two fields of equal size
// swapped in a decoder (which no size check sees) fail here.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <vector>

#include "shaders/shared/raster.h"
#include "shaders/shared/shade_words.h"

namespace vks {
namespace {

// `count` records of T whose words all differ (each a normal float, so that
// no bit pattern is lost on the way), but for the padding words, which the
// host writes as 0 and the decoders return as 0.
template <class T>
std::vector<uint32_t> distinct_words(size_t count, std::vector<size_t> pad_offsets = {}) {
  const size_t per = sizeof(T) / 4;
  std::vector<uint32_t> words(count * per);
  for (size_t i = 0; i < words.size(); ++i) words[i] = 0x3f800000u + uint32_t(i) * 4099u;
  for (size_t r = 0; r < count; ++r)
    for (size_t offset : pad_offsets) words[r * per + offset / 4] = 0;
  return words;
}

template <class T>
T record(const std::vector<uint32_t>& words, size_t i) {
  T t;
  std::memcpy(&t, words.data() + i * (sizeof(T) / 4), sizeof(T));
  return t;
}

template <class T>
::testing::AssertionResult same_fields(const T& got, const T& want) {
  uint32_t a[sizeof(T) / 4], b[sizeof(T) / 4];
  std::memcpy(a, &got, sizeof(T));
  std::memcpy(b, &want, sizeof(T));
  for (size_t w = 0; w < sizeof(T) / 4; ++w)
    if (a[w] != b[w])
      return ::testing::AssertionFailure()
             << "word " << w << " (byte " << 4 * w << ") reads " << a[w] << ", not " << b[w];
  return ::testing::AssertionSuccess();
}

// Decodes records 0..2 from a view of `per_texel` words per texel.
template <class T, class Decode>
void expect_decoded(Decode decode, uint per_texel, std::vector<size_t> pads = {}) {
  const std::vector<uint32_t> words = distinct_words<T>(3, pads);
  const usamplerBuffer view{words.data(), per_texel};
  for (uint i = 0; i < 3; ++i) EXPECT_TRUE(same_fields(decode(view, i), record<T>(words, i))) << "record " << i;
}

TEST(TexelWords, EachShadingStructComesBackFieldByField) {
  expect_decoded<TriShade>(tri_shade_at, 4, {offsetof(TriShade, pad0)});
  expect_decoded<Vertex>(vertex_at, 4, {offsetof(Vertex, pad0), offsetof(Vertex, pad1)});
  expect_decoded<Material>(material_at, 4, {offsetof(Material, pad0), offsetof(Material, pad1)});
  expect_decoded<Light>(light_at, 4);
  expect_decoded<Corners>(corners_at, 4,
                          {offsetof(Corners, pad), offsetof(Corners, pad) + 4, offsetof(Corners, pad) + 8});
  expect_decoded<ShadowMap>(shadow_map_at, 4,
                            {offsetof(ShadowMap, pad0), offsetof(ShadowMap, pad1), offsetof(ShadowMap, pad2)});
}

TEST(TexelWords, RasterRecordsComeBackFromBothViews) {
  expect_decoded<RasterTri>([](usamplerBuffer v, uint i) { return raster_tri_of(raster_tri_words_at(v, i)); }, 1);
  expect_decoded<RasterTri>([](usamplerBuffer v, uint i) { return raster_tri_of(raster_tri_texels_at(v, i)); }, 2);
  expect_decoded<RasterJob>(raster_job_at, 1);
}

TEST(TexelWords, TextureHeadsAndLevelOffsets) {
  const std::vector<uint32_t> words =
      distinct_words<TextureInfo>(3, {offsetof(TextureInfo, pad0), offsetof(TextureInfo, pad1)});
  const usamplerBuffer view{words.data(), 4};
  for (uint i = 0; i < 3; ++i) {
    const TextureInfo t = record<TextureInfo>(words, i);
    EXPECT_TRUE(same_fields(texture_head_at(view, i), texture_head(t))) << "record " << i;
    for (uint level = 0; level < 16; ++level)
      EXPECT_EQ(texture_level_offset_at(view, i, level), t.level_offset[level]) << "record " << i << " level " << level;
  }
}

TEST(TexelWords, ZBufferKeysJoinTheirTwoWords) {
  const std::vector<uint32_t> words{0x89abcdefu, 0x01234567u, 7u, 9u};
  const usamplerBuffer view{words.data(), 2};
  EXPECT_EQ(zbuf_key(view, 0), 0x0123456789abcdefull);
  EXPECT_EQ(zbuf_key(view, 1), 0x0000000900000007ull);
}

}  // namespace
}  // namespace vks

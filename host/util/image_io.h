// Image output. Every file is written to a temporary name beside the target
// and renamed into place, so a failed or interrupted run leaves no partial file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vks {

// ".png", ".pfm", ... of a path (what decides an image file's format).
std::string file_extension(const std::string& path);

// RGBA8 pixels (row 0 at the top) -> 8-bit RGB PNG.
void write_png(const std::string& path, int width, int height, const std::vector<uint32_t>& rgba8);
void write_png(const std::string& path, int width, int height, const uint32_t* rgba8);  // width x height of them
// The same PNG's bytes, for a stream.
std::vector<unsigned char> encode_png(int width, int height, const uint32_t* rgba8);
// The same of 8-bit RGB pixels anywhere in memory: pixel (x, y)'s red at
// rgb + y * row_stride + x * pixel_stride, its green and blue after it.
std::vector<unsigned char> encode_png(int width, int height, const uint8_t* rgb, ptrdiff_t pixel_stride,
                                      ptrdiff_t row_stride);
// Raw DEFLATE of `bytes` at the PNG's level (a zip entry's data), and their CRC-32 in `crc`.
std::vector<unsigned char> deflate_raw(const void* data, size_t bytes, uint32_t& crc);

// Linear floats (`channels` 1 or 3 per pixel, row 0 at the top) -> PFM, whose
// rows are stored bottom to top, little endian (negative scale).
void write_pfm(const std::string& path, int width, int height, int channels, const std::vector<float>& pixels);

// Linear floats (`channels` 1 or 3, row 0 at the top) -> OpenEXR (32-bit float
// channels, ZIP compressed) through tinyexr.
void write_exr(const std::string& path, int width, int height, int channels, const std::vector<float>& pixels);

struct PfmImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // row 0 at the top
};
PfmImage read_pfm(const std::string& path);
PfmImage read_exr(const std::string& path);  // RGB (alpha dropped), row 0 at the top

}  // namespace vks

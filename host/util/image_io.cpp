#include "util/image_io.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

// stb's reader lives here, once (diff and the textures use it; util/png.cpp writes PNGs).
#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
// The formats vkscan reads (textures, `vkscan diff`), and no other: stb's
// other parsers are left out, among them its PNM header's, whose numbers
// overflow an int (found by fuzz_image).
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb/stb_image.h>
#include <tinyexr.h>

namespace vks {
namespace {

// Writes through `emit(temp_path)` and renames the result over `path`.
template <class Emit>
void write_atomically(const std::string& path, Emit&& emit) {
  std::string temp = path + ".tmp" + std::to_string(::getpid());
  bool ok = false;
  try {
    ok = emit(temp);
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(temp, path, ec);
  if (!ok || ec) {
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": cannot write file" + (ec ? ": " + ec.message() : ""));
  }
}

}  // namespace

std::string file_extension(const std::string& path) { return std::filesystem::path(path).extension().string(); }

void write_png(const std::string& path, int width, int height, const std::vector<uint32_t>& rgba8) {
  write_png(path, width, height, rgba8.data());
}

void write_png(const std::string& path, int width, int height, const uint32_t* rgba8) {
  const std::vector<unsigned char> png = encode_png(width, height, rgba8);
  write_atomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    return bool(out.flush());
  });
}

void write_pfm(const std::string& path, int width, int height, int channels, const std::vector<float>& pixels) {
  write_atomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << (channels == 3 ? "PF" : "Pf") << "\n" << width << " " << height << "\n-1.0\n";
    for (int y = height - 1; y >= 0; --y)
      out.write(reinterpret_cast<const char*>(&pixels[size_t(y) * width * channels]),
                std::streamsize(sizeof(float)) * width * channels);
    return bool(out.flush());
  });
}

void write_exr(const std::string& path, int width, int height, int channels, const std::vector<float>& pixels) {
  write_atomically(path, [&](const std::string& temp) {
    const char* err = nullptr;
    if (SaveEXR(pixels.data(), width, height, channels, 0, temp.c_str(), &err) == TINYEXR_SUCCESS) return true;
    std::string why = err ? err : "cannot write";
    FreeEXRErrorMessage(err);
    throw std::runtime_error(path + ": " + why);
  });
}

PfmImage read_exr(const std::string& path) {
  float* rgba = nullptr;
  const char* err = nullptr;
  PfmImage im;
  if (LoadEXR(&rgba, &im.width, &im.height, path.c_str(), &err) != TINYEXR_SUCCESS) {
    std::string why = err ? err : "cannot read";
    FreeEXRErrorMessage(err);
    throw std::runtime_error(path + ": " + why);
  }
  im.channels = 3;
  im.pixels.resize(size_t(im.width) * im.height * 3);
  for (size_t p = 0; p < size_t(im.width) * im.height; ++p)
    for (int k = 0; k < 3; ++k) im.pixels[p * 3 + k] = rgba[p * 4 + k];
  std::free(rgba);
  return im;
}

PfmImage read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::string magic;
  double scale = 0;
  PfmImage im;
  in >> magic >> im.width >> im.height >> scale;
  in.get();
  if ((magic != "PF" && magic != "Pf") || !in || im.width <= 0 || im.height <= 0 || scale >= 0)
    throw std::runtime_error(path + ": not a little-endian PFM file");
  im.channels = magic == "PF" ? 3 : 1;
  const size_t row = size_t(im.width) * im.channels;
  im.pixels.resize(row * im.height);
  for (int y = im.height - 1; y >= 0; --y)
    in.read(reinterpret_cast<char*>(&im.pixels[size_t(y) * row]), std::streamsize(row * sizeof(float)));
  if (!in) throw std::runtime_error(path + ": truncated PFM file");
  return im;
}

}  // namespace vks

// `vkscan diff A B`: per-pixel difference statistics of two images (PNG as
// 8-bit values, PFM and EXR as floats), for golden-image checks in CI: the exit code
// is 1 when more than --max-fraction of the values differ by more than
// --tolerance, and --heatmap writes |A - B| as a picture.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <stb/stb_image.h>

#include "app/cli.h"
#include "util/image_io.h"

namespace vks {
namespace {

// Channels as floats in [0, 1] for PNG, as stored for PFM; always 3 per pixel.
PfmImage read_any(const std::string& path) {
  const std::string ext = file_extension(path);
  PfmImage im;
  if (ext == ".pfm") {
    im = read_pfm(path);
  } else if (ext == ".exr") {
    im = read_exr(path);
  } else if (ext == ".png") {
    int n = 0;
    unsigned char* data = stbi_load(path.c_str(), &im.width, &im.height, &n, 3);
    if (!data) throw std::runtime_error(path + ": " + (stbi_failure_reason() ? stbi_failure_reason() : "cannot read"));
    im.channels = 3;
    im.pixels.assign(data, data + size_t(im.width) * im.height * 3);
    for (float& v : im.pixels) v /= 255.0f;
    stbi_image_free(data);
  } else {
    throw std::invalid_argument(path + ": diff reads .png, .pfm and .exr images");
  }
  if (im.channels == 1) {  // grey to RGB, so that any two images compare
    std::vector<float> rgb;
    for (float v : im.pixels) rgb.insert(rgb.end(), {v, v, v});
    im.pixels = rgb, im.channels = 3;
  }
  return im;
}

}  // namespace

int run_diff(const Command& c) {
  const PfmImage a = read_any(c.diff_a), b = read_any(c.diff_b);
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument(c.diff_a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + ", " +
                                c.diff_b + " is " + std::to_string(b.width) + "x" + std::to_string(b.height));
  const bool png = file_extension(c.diff_a) == ".png";
  const double scale = png ? 255.0 : 1.0;  // report PNG differences in 8-bit steps
  double max = 0, sum = 0, sq = 0;
  size_t over = 0;
  std::vector<uint32_t> heat(size_t(a.width) * a.height);
  for (size_t p = 0; p < heat.size(); ++p) {
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
      double d = std::abs(double(a.pixels[p * 3 + k]) - double(b.pixels[p * 3 + k])) * scale;
      worst = std::max(worst, d);
      sum += d, sq += d * d;
      over += d > c.diff_tolerance;
    }
    max = std::max(max, worst);
    uint32_t v = uint32_t(std::min(255.0, worst / std::max(c.diff_tolerance, 1e-12) * 64.0));
    heat[p] = v | (uint32_t(v / 4) << 8) | (uint32_t(255 - v) << 16) | (255u << 24);
  }
  const double n = double(heat.size()) * 3;
  const double mse = sq / n, peak = png ? 255.0 : 1.0;
  const double psnr = mse > 0 ? 10 * std::log10(peak * peak / mse) : INFINITY;
  std::printf("max %.6g, mean %.6g, over tolerance %zu of %.0f values (%.4f%%), PSNR %.2f dB\n", max, sum / n, over, n,
              100.0 * double(over) / n, psnr);
  if (!c.diff_heatmap.empty()) write_png(c.diff_heatmap, a.width, a.height, heat);
  return double(over) / n > c.diff_max_fraction ? 1 : 0;
}

}  // namespace vks

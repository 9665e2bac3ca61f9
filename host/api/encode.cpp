// The API's file encodings: the PNG the command line writes.
#include <stdexcept>
#include <string>

#include "util/image_io.h"
#include "vkscan/vkscan.h"

namespace vkscan {

std::vector<unsigned char> encode_png(int width, int height, const uint8_t* rgb, std::ptrdiff_t pixel_stride,
                                      std::ptrdiff_t row_stride) {
  if (width < 1 || height < 1 || width > (1 << 24) || height > (1 << 24))
    throw std::invalid_argument("width, height: " + std::to_string(width) + " x " + std::to_string(height) +
                                ": from 1 to 16777216 per side");
  if (!rgb) throw std::invalid_argument("rgb: no pixels");
  return vks::encode_png(width, height, rgb, pixel_stride, row_stride);
}

}  // namespace vkscan

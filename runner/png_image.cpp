#include "runner/png_image.h"

#include <png.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace ser {

std::vector<uint8_t> encodePng(const Image& image) {
  if (image.width == 0 || image.height == 0 || image.rgba.size() != size_t(image.width) * image.height * 4)
    throw std::runtime_error("encodePng: the pixels do not match " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " RGBA");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = image.width;
  png.height = image.height;
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  // The simplified API: first the size, then the bytes.
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng: ") + png.message);
  std::vector<uint8_t> out(size);
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.rgba.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng: ") + png.message);
  out.resize(size);
  return out;
}

Image differenceImage(const Image& expected, const Image& got) {
  Image d{expected.width, expected.height, std::vector<uint8_t>(expected.rgba.size())};
  const bool sameSize = expected.width == got.width && expected.height == got.height;
  for (size_t p = 0; p < expected.rgba.size(); p += 4) {
    int delta = 255;  // images of different sizes differ everywhere
    if (sameSize) {
      delta = 0;
      for (size_t c = 0; c < 4; ++c) delta = std::max(delta, std::abs(int(expected.rgba[p + c]) - int(got.rgba[p + c])));
    }
    if (delta > 0) {
      d.rgba[p] = static_cast<uint8_t>(std::max(64, delta));
      d.rgba[p + 1] = d.rgba[p + 2] = 0;
    } else {
      for (size_t c = 0; c < 3; ++c) d.rgba[p + c] = expected.rgba[p + c] / 4;
    }
    d.rgba[p + 3] = 255;
  }
  return d;
}

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

nlohmann::json imageComparisonJson(const std::string& label, const Image& expected, const Image& got) {
  const Image diff = differenceImage(expected, got);
  size_t differing = 0;
  if (expected.width != got.width || expected.height != got.height) differing = size_t(expected.width) * expected.height;
  else
    for (size_t p = 0; p < expected.rgba.size(); p += 4)
      differing += !std::equal(&expected.rgba[p], &expected.rgba[p] + 4, &got.rgba[p]);
  return {{"label", label},
          {"width", expected.width},
          {"height", expected.height},
          {"differing_pixels", differing},
          {"expected", base64(encodePng(expected))},
          {"got", base64(encodePng(got))},
          {"diff", base64(encodePng(diff))}};
}

}  // namespace ser

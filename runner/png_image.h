// Pictures for the HTML report. A case whose output is image-shaped (a render target, a per-pixel buffer)
// hands its expected and actual images to imageComparisonJson; the record then carries the expected, got
// and difference pictures as PNG (libpng), base64-encoded, and html_report.h shows them inline, so that the
// page stays one file with no outside resources.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ser {

struct Image {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, rows top to bottom
};

// Throws std::runtime_error when libpng refuses (an empty image, a size that does not match).
std::vector<uint8_t> encodePng(const Image& image);
// Where the two differ, red scaled by the largest channel difference (at least 64, so that one-off
// differences show); where they agree, the expected image darkened to a quarter.
Image differenceImage(const Image& expected, const Image& got);
std::string base64(const std::vector<uint8_t>& bytes);

// {"label", "width", "height", "differing_pixels", "expected", "got", "diff"} (the three as base64 PNG).
nlohmann::json imageComparisonJson(const std::string& label, const Image& expected, const Image& got);

}  // namespace ser

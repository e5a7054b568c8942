// The runner's pure parts: the image hook of the HTML report (PNG through libpng, read back here), the
// child message framing, XML escaping, the --measure table.
#include <png.h>

#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "runner/child_protocol.h"
#include "runner/html_report.h"
#include "runner/junit_report.h"
#include "runner/png_image.h"
#include "framework/compare/error_stats.h"
#include "runner/report.h"

namespace ser {
namespace {

Image solid(uint32_t w, uint32_t h, uint8_t r, uint8_t g, uint8_t b) {
  Image img{w, h, {}};
  for (uint32_t i = 0; i < w * h; ++i) img.rgba.insert(img.rgba.end(), {r, g, b, 255});
  return img;
}

std::vector<uint8_t> fromBase64(const std::string& s) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = acc << 6 | static_cast<uint32_t>(digits.find(c));
    bits += 6;
    if (bits >= 8) out.push_back(static_cast<uint8_t>(acc >> (bits -= 8)));
  }
  return out;
}

Image decodePng(const std::vector<uint8_t>& bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) << png.message;
  png.format = PNG_FORMAT_RGBA;
  Image img{png.width, png.height, std::vector<uint8_t>(PNG_IMAGE_SIZE(png))};
  EXPECT_TRUE(png_image_finish_read(&png, nullptr, img.rgba.data(), 0, nullptr)) << png.message;
  return img;
}

TEST(Base64, KnownVectors) {
  EXPECT_EQ(base64({}), "");
  EXPECT_EQ(base64({'f'}), "Zg==");
  EXPECT_EQ(base64({'f', 'o'}), "Zm8=");
  EXPECT_EQ(base64({'f', 'o', 'o', 'b', 'a', 'r'}), "Zm9vYmFy");
}

// A synthetic image-shaped output: 4x3 blue, one pixel of the result green.
TEST(ImageComparison, PngsDecodeToTheImagesAndTheDifferenceMarksThePixel) {
  const Image expected = solid(4, 3, 0, 0, 200);
  Image got = expected;
  got.rgba[(1 * 4 + 2) * 4 + 1] = 255;  // pixel (2, 1): green channel
  const nlohmann::json j = imageComparisonJson("color", expected, got);
  EXPECT_EQ(j["label"], "color");
  EXPECT_EQ(j["differing_pixels"], 1);
  EXPECT_EQ(decodePng(fromBase64(j["expected"])).rgba, expected.rgba);
  EXPECT_EQ(decodePng(fromBase64(j["got"])).rgba, got.rgba);
  const Image diff = decodePng(fromBase64(j["diff"]));
  ASSERT_EQ(diff.width, 4u);
  EXPECT_EQ(diff.rgba[(1 * 4 + 2) * 4 + 0], 255);  // red where they differ, by the full difference
  EXPECT_EQ(diff.rgba[(1 * 4 + 2) * 4 + 2], 0);
  EXPECT_EQ(diff.rgba[2], 200 / 4);  // elsewhere the expected image, darkened
}

TEST(ImageComparison, AMismatchedBufferIsRefused) {
  Image bad{2, 2, std::vector<uint8_t>(3)};
  EXPECT_THROW(encodePng(bad), std::runtime_error);
}

TEST(HtmlReport, ShowsTheImagesInline) {
  Report report(nlohmann::json{{"name", "llvmpipe"}}, false);
  CaseRecord r;
  r.name = "scene.synthetic";
  r.result = Result::fail("1 pixel differs");
  r.images = nlohmann::json::array({imageComparisonJson("color", solid(2, 2, 9, 9, 9), solid(2, 2, 9, 9, 10))});
  report.add(r);
  const std::string html = htmlReport(report, nullptr);
  EXPECT_NE(html.find("color (2x2, 4 pixels differ): <img alt=\"expected\" title=\"expected\" src=\"data:image/png;base64,iVBOR"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"Fail\" id=\"scene.synthetic\">"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing from outside
}

TEST(MessageReader, SplitsOutputFromMessagesInOrder) {
  MessageReader reader;
  const std::string stream = std::string("printed\n") + std::string(kMessageMarker) + "START a.b\npartial" +
                             std::string(kMessageMarker) + "END {}\n";
  // Byte by byte: a message split across reads is still whole.
  for (char c : stream) reader.feed(std::string_view(&c, 1));
  reader.finish();
  std::string text, messages;
  for (const auto& e : reader.take()) (e.message ? messages : text) += e.message ? e.type + "(" + e.payload + ")" : e.payload;
  EXPECT_EQ(text, "printed\npartial");
  EXPECT_EQ(messages, "START(a.b)END({})");
}

TEST(MessageReader, AStraySeparatorIsOutput) {
  MessageReader reader;
  reader.feed("x\x1eyz\n");
  reader.finish();
  std::string text;
  for (const auto& e : reader.take()) text += e.payload;
  EXPECT_EQ(text, "x\x1eyz\n");
}

TEST(Junit, EscapesMarkup) { EXPECT_EQ(xmlEscape("a<b & \"c\"\x01"), "a&lt;b &amp; &quot;c&quot;?"); }

// The --measure table is of the passing cases: a QualityWarning beyond float precision would show only
// its own (unbounded) error.
TEST(Report, MeasureTableLeavesOutCasesThatDidNotPass) {
  Report report(nlohmann::json::object(), false);
  auto withError = [](Status status, double err) {
    CaseRecord r;
    r.name = status == Status::Pass ? "a.pass" : "b.warning";
    r.result.status = status;
    auto stats = std::make_shared<ErrorStats>();
    stats->add("t", 1.0, 1.0 + err, 1e-5, 1.0);
    r.result.errors = stats;
    return r;
  };
  report.add(withError(Status::Pass, 2e-6));
  report.add(withError(Status::QualityWarning, 5.0));
  std::ostringstream out;
  report.printErrors(out);
  EXPECT_NE(out.str().find("1 cases that did not pass left out"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("2e-06"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find(" 5 "), std::string::npos) << out.str();
}

}  // namespace
}  // namespace ser

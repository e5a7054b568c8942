// Typed expectations for buffer outputs. Each check names the item (ray index), the field, the expected and
// actual values and the tolerance; the first few mismatches are reported verbatim, all are counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/status.h"

namespace ser {

class Expectations {
 public:
  explicit Expectations(std::string item = "ray") : item_(std::move(item)) {}

  void equal(size_t index, std::string_view field, uint64_t expected, uint64_t got);
  void equalHex(size_t index, std::string_view field, uint32_t expected, uint32_t got);
  // The same bits (a value the implementation only passes through): +0 and -0 differ, a NaN matches only
  // the same NaN.
  void bitExact(size_t index, std::string_view field, float expected, float got);
  // |got - expected| <= tolerance (absolute).
  void near(size_t index, std::string_view field, double expected, double got, double tolerance);
  // Records a mismatch described by the caller (e.g. "matches none of 3 acceptable outcomes: ...").
  void mismatch(size_t index, std::string_view field, std::string description);
  void check() { ++checks_; }

  bool ok() const { return mismatches_ == 0; }
  size_t mismatches() const { return mismatches_; }
  size_t checks() const { return checks_; }
  // Pass ("N checks"), or Fail listing the first mismatches.
  Result result() const;

  static constexpr size_t kShown = 8;

 private:
  void record(size_t index, std::string_view field, std::string text);
  std::string item_;
  std::vector<std::string> shown_;
  size_t mismatches_ = 0;
  size_t checks_ = 0;
};

}  // namespace ser

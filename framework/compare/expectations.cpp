#include "framework/compare/expectations.h"

#include <bit>
#include <cmath>
#include <cstdio>

namespace ser {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%x", v);
  return buf;
}

}  // namespace

void Expectations::record(size_t index, std::string_view field, std::string text) {
  ++mismatches_;
  if (shown_.size() < kShown)
    shown_.push_back(item_ + " " + std::to_string(index) + ", " + std::string(field) + ": " + std::move(text));
}

void Expectations::equal(size_t index, std::string_view field, uint64_t expected, uint64_t got) {
  ++checks_;
  if (expected != got) record(index, field, "expected " + std::to_string(expected) + ", got " + std::to_string(got));
}

void Expectations::equalHex(size_t index, std::string_view field, uint32_t expected, uint32_t got) {
  ++checks_;
  if (expected != got) record(index, field, "expected " + hex(expected) + ", got " + hex(got));
}

void Expectations::bitExact(size_t index, std::string_view field, float expected, float got) {
  ++checks_;
  if (std::bit_cast<uint32_t>(expected) != std::bit_cast<uint32_t>(got))
    record(index, field, "expected " + num(expected) + ", got " + num(got) + " (bit-exact)");
}

void Expectations::near(size_t index, std::string_view field, double expected, double got, double tolerance) {
  ++checks_;
  // NaN never passes: !(x <= tol) is true for NaN.
  if (!(std::fabs(got - expected) <= tolerance))
    record(index, field,
           "expected " + num(expected) + ", got " + num(got) + " (tolerance " + num(tolerance) + ", off by " +
               num(std::fabs(got - expected)) + ")");
}

void Expectations::mismatch(size_t index, std::string_view field, std::string description) {
  ++checks_;
  record(index, field, std::move(description));
}

Result Expectations::result() const {
  if (mismatches_ == 0) return Result::pass(std::to_string(checks_) + " checks");
  std::string msg = std::to_string(mismatches_) + " of " + std::to_string(checks_) + " checks failed";
  if (mismatches_ > shown_.size()) msg += " (first " + std::to_string(shown_.size()) + " shown)";
  msg += ":";
  for (const auto& s : shown_) msg += "\n  " + s;
  return Result::fail(msg);
}

}  // namespace ser

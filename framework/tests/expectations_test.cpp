#include <cmath>

#include <gtest/gtest.h>

#include "framework/compare/expectations.h"

namespace ser {
namespace {

TEST(Expectations, PassCountsChecks) {
  Expectations e;
  e.equal(0, "hit", 1, 1);
  e.near(0, "t", 2.0, 2.0000001, 1e-6);
  const Result r = e.result();
  EXPECT_EQ(r.status, Status::Pass);
  EXPECT_EQ(r.message, "2 checks");
}

TEST(Expectations, FailureNamesRayFieldValuesAndTolerance) {
  Expectations e;
  e.equal(3, "primitive id", 4, 5);
  e.near(7, "t", 2.0, 2.5, 1e-6);
  const Result r = e.result();
  EXPECT_EQ(r.status, Status::Fail);
  EXPECT_EQ(r.message,
            "2 of 2 checks failed:\n  ray 3, primitive id: expected 4, got 5\n"
            "  ray 7, t: expected 2, got 2.5 (tolerance 1e-06, off by 0.5)");
}

TEST(Expectations, NanNeverPasses) {
  Expectations e;
  e.near(0, "t", 1.0, std::nan(""), 1e30);
  EXPECT_FALSE(e.ok());
}

TEST(Expectations, ShowsOnlyTheFirstMismatches) {
  Expectations e("item");
  for (int i = 0; i < 20; ++i) e.equal(i, "v", 0, 1);
  const Result r = e.result();
  EXPECT_EQ(e.mismatches(), 20u);
  EXPECT_NE(r.message.find("20 of 20 checks failed (first 8 shown)"), std::string::npos);
  EXPECT_EQ(r.message.find("item 8,"), std::string::npos);
}

TEST(Expectations, HexForBitPatterns) {
  Expectations e;
  e.equalHex(1, "hit kind", 0xFE, 0xFF);
  EXPECT_NE(e.result().message.find("expected 0xfe, got 0xff"), std::string::npos);
}

TEST(Expectations, BitExactComparesBitsAndPrintsEveryDigit) {
  Expectations e;
  e.bitExact(0, "tMin", 0.0f, -0.0f);  // equal as numbers, not as bits
  e.bitExact(1, "t", 1.0f, std::nextafter(1.0f, 2.0f));
  e.bitExact(2, "t", std::nanf(""), std::nanf(""));
  e.bitExact(3, "t", 0.5f, 0.5f);
  const Result r = e.result();
  EXPECT_EQ(e.checks(), 4u);
  EXPECT_EQ(e.mismatches(), 2u);  // one NaN is bit-equal to the same NaN
  EXPECT_NE(r.message.find("ray 0, tMin: expected 0, got -0 (bit-exact)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("ray 1, t: expected 1, got 1.00000012 (bit-exact)"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace ser

#include <gtest/gtest.h>

#include "framework/core/status.h"

namespace ser {
namespace {

TEST(Status, NamesRoundTrip) {
  for (Status s : kAllStatuses) EXPECT_EQ(parseStatus(statusName(s)), s);
  EXPECT_EQ(parseStatus("Passed"), std::nullopt);
}

TEST(Status, FailuresAreFailCrashTimeout) {
  EXPECT_TRUE(isFailure(Status::Fail));
  EXPECT_TRUE(isFailure(Status::Crash));
  EXPECT_TRUE(isFailure(Status::Timeout));
  EXPECT_FALSE(isFailure(Status::NotSupported));
  EXPECT_FALSE(isFailure(Status::QualityWarning));
  EXPECT_FALSE(isFailure(Status::CompatibilityWarning));
  EXPECT_FALSE(isFailure(Status::Pass));
}

}  // namespace
}  // namespace ser

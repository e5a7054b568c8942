#include <set>

#include <gtest/gtest.h>

#include "framework/scene/library.h"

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

// Only a Fail on a scene with a reason changes, and it says why.
TEST(Status, BeyondFloatTurnsOnlyAFailIntoAQualityWarning) {
  EXPECT_EQ(beyondFloat(Result::fail("x"), "").status, Status::Fail);
  const Result r = beyondFloat(Result::fail("world-to-object: NaN"), "det 1e+60");
  EXPECT_EQ(r.status, Status::QualityWarning);
  EXPECT_EQ(r.message, "beyond float precision (det 1e+60): world-to-object: NaN");
  EXPECT_EQ(beyondFloat(Result::pass(), "det 1e+60").status, Status::Pass);
  EXPECT_EQ(beyondFloat(Result::notSupported("n"), "det 1e+60").status, Status::NotSupported);
}

// Exactly the instance scales whose 3x3 determinant leaves the float range are marked (1e10 and 1e-10,
// det 1e30 and 1e-30, are not: a float inverse through the determinant still works there).
TEST(Status, OnlyTheThreeOutOfRangeInstanceScalesAreBeyondFloat) {
  std::set<std::string> marked;
  for (const Scene& s : sceneLibrary())
    if (!s.beyondFloat.empty()) marked.insert(s.name);
  EXPECT_EQ(marked, (std::set<std::string>{"extreme_instance_scale_1e15_rotated", "extreme_instance_scale_1e20",
                                           "extreme_instance_scale_1em20"}));
}

}  // namespace
}  // namespace ser

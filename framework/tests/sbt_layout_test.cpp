#include <gtest/gtest.h>

#include "framework/vk/check.h"
#include "framework/vk/sbt.h"

namespace ser {
namespace {

// lavapipe: handle 32, handle alignment 16, base alignment 32. NVIDIA: 32 / 32 / 64.
TEST(SbtLayout, StrideIsHandlePlusDataRoundedToHandleAlignment) {
  auto l = layoutSbtRegion(3, 4, 32, 16, 32, 4096);
  EXPECT_EQ(l.stride, 48u);  // 32 + 4 -> 48
  EXPECT_EQ(l.size, 160u);   // 3 * 48 = 144 -> next multiple of 32
  l = layoutSbtRegion(1, 0, 32, 32, 64, 4096);
  EXPECT_EQ(l.stride, 32u);
  EXPECT_EQ(l.size, 64u);
}

TEST(SbtLayout, EmptyRegion) {
  const auto l = layoutSbtRegion(0, 100, 32, 16, 32, 4096);
  EXPECT_EQ(l.stride, 0u);
  EXPECT_EQ(l.size, 0u);
}

TEST(SbtLayout, StrideAboveDeviceLimitIsNotSupported) {
  EXPECT_THROW(layoutSbtRegion(1, 4096, 32, 32, 64, 4096), NotSupportedError);
  EXPECT_NO_THROW(layoutSbtRegion(1, 4064, 32, 32, 64, 4096));  // exactly 4096
}

}  // namespace
}  // namespace ser

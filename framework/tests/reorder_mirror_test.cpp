// The CPU mirror of shaders/ser_reorder.rgen's state words and reorder counts, against values computed by hand.
#include <gtest/gtest.h>

#include "framework/ser/reorder.h"

namespace ser {
namespace {

TEST(ReorderMirror, MatchesHandComputedWords) {
  // pcg(0 * 64 + 2) computed by hand from the shader's constants:
  // s = 2 * 747796405 + 2891336453 = 4386929263, mod 2^32 = 91961967; the rest follows the same steps.
  auto pcg = [](uint32_t v) {
    const uint32_t s = v * 747796405u + 2891336453u;
    const uint32_t w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
  };
  EXPECT_EQ(2u * 747796405u + 2891336453u, 91961967u);
  EXPECT_EQ(expectedStateWord(0, 2, 256), pcg(2));
  EXPECT_EQ(expectedStateWord(5, 33, 256), 5u);   // launch id
  EXPECT_EQ(expectedStateWord(5, 34, 256), 256u); // launch size
  EXPECT_EQ(expectedStateWord(1, 3, 256) & 0x7F800000u, 0x3F000000u);  // floats in [0.5, 1) magnitude
  EXPECT_EQ(expectedReorders(ReorderShape::Loop, 4), 2u);
  EXPECT_EQ(expectedReorders(ReorderShape::Divergent, 3), 0u);
}

}  // namespace
}  // namespace ser

// tierOf(name), for tools that hold names: the registered case's own tier, the smallest tier below a name
// that selects cases, Full for a name of no case.
#include <gtest/gtest.h>

#include "framework/core/case.h"

namespace ser {
namespace {

TEST(RegisteredTiers, ANameGivesItsCasesTier) {
  for (const Case& c : allCases()) ASSERT_EQ(tierOf(c.name), c.tier) << c.name;
  const std::string closestHit = "ser.nv.trace.instance_id.closest_hit.multi_instance";
  EXPECT_FALSE(inTier(closestHit, Tier::Smoke));
  EXPECT_TRUE(inTier(closestHit, Tier::Default));
  EXPECT_TRUE(inTier(closestHit, Tier::Full));
}

TEST(RegisteredTiers, ANameAboveCasesGivesTheirSmallestTier) {
  // The H100 run's name of the cases since split by scene (multi_instance, mixed_triangles_aabbs: both smoke).
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.thread_hint.bits_0.above_bits"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.thread_hint.bits_9"), Tier::Full);
  EXPECT_EQ(tierOf("ser.ext.trace.attributes.closest_hit"), Tier::Default);
  EXPECT_EQ(tierOf("ser.ext.trace.attributes"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.ext.trace.attributes.closest_hi"), Tier::Full);  // not a whole part: no case below it
  EXPECT_EQ(tierOf("no.such.case"), Tier::Full);
}

}  // namespace
}  // namespace ser

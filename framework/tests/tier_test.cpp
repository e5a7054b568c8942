// Tiers are decided by case name: each family's axes land in the tier the README promises.
#include <gtest/gtest.h>

#include "framework/core/tier.h"

namespace ser {
namespace {

TEST(Tier, ParsesTheThreeNamesOnly) {
  EXPECT_EQ(parseTier("smoke"), Tier::Smoke);
  EXPECT_EQ(parseTier("default"), Tier::Default);
  EXPECT_EQ(parseTier("full"), Tier::Full);
  EXPECT_FALSE(parseTier("Full"));
  EXPECT_FALSE(parseTier(""));
  EXPECT_STREQ(tierName(Tier::Default), "default");
}

TEST(Tier, ScenesSplitIntoSmokeAndDefault) {
  EXPECT_EQ(tierOf("scene.single_triangle"), Tier::Smoke);
  EXPECT_EQ(tierOf("scene.aabb_spheres"), Tier::Smoke);
  EXPECT_EQ(tierOf("scene.oblique_transformed"), Tier::Default);
  EXPECT_EQ(tierOf("scene.extreme_instance_scale_1e20"), Tier::Default);  // every scene is validated by default
  EXPECT_EQ(tierOf("core.smoke.single_triangle"), Tier::Smoke);
}

TEST(Tier, HitObjectFamiliesByStageAndScene) {
  EXPECT_EQ(tierOf("ser.nv.trace.instance_id.raygen.multi_instance"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.trace.instance_id.closest_hit.multi_instance"), Tier::Default);
  EXPECT_EQ(tierOf("ser.ext.record_miss.is_miss.miss.misses"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.record_hit.hit_kind.raygen.facing_and_culling"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.trace.ray_t_max.raygen.extreme_t_range"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.trace.ray_t_max.closest_hit.extreme_t_range"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.trace.ray_t_max.raygen.extreme_values"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.trace.ray_t_max.closest_hit.extreme_values"), Tier::Full);
  EXPECT_EQ(tierOf("ser.ext.trace.attributes.miss.watertight_cube"), Tier::Full);
  EXPECT_EQ(tierOf("ser.ext.trace.attributes.closest_hit.grazing_rays"), Tier::Full);
}

TEST(Tier, ReorderHintBitsAndHitObjectForms) {
  for (const char* bits : {"0", "1", "16", "32"})
    EXPECT_EQ(tierOf(std::string("ser.nv.reorder.hint.bits_") + bits + ".per_lane"), Tier::Smoke) << bits;
  for (const char* bits : {"2", "3", "4", "8", "15", "17", "24", "31"})
    EXPECT_EQ(tierOf(std::string("ser.ext.reorder.hint.bits_") + bits + ".zero"), Tier::Default) << bits;
  for (const char* bits : {"5", "9", "23", "30"})
    EXPECT_EQ(tierOf(std::string("ser.ext.reorder.hint.bits_") + bits + ".all_ones"), Tier::Full) << bits;
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.execute_then_reorder.attributes.aabb_spheres"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.two_hit_objects.any_hit_accept"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.two_hit_objects.extreme_values"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.thread_hint.bits_16.per_lane.multi_instance"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.thread_hint.bits_9.instance_id.mixed_triangles_aabbs"), Tier::Full);
  EXPECT_EQ(tierOf("ser.nv.reorder.hit_object.both_payloads.multi_instance"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.nv.reorder.large_launch.65536.per_lane"), Tier::Default);
  EXPECT_EQ(tierOf("ser.nv.reorder.live_state.int64.raygen"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.ext.query.property.reordering_hint"), Tier::Smoke);
  EXPECT_EQ(tierOf("ser.query.consistency.ext_nv_reordering_hint"), Tier::Smoke);
}

TEST(Tier, EachTierHoldsTheSmallerOnes) {
  const std::string name = "ser.nv.trace.instance_id.closest_hit.multi_instance";
  EXPECT_FALSE(inTier(name, Tier::Smoke));
  EXPECT_TRUE(inTier(name, Tier::Default));
  EXPECT_TRUE(inTier(name, Tier::Full));
}

}  // namespace
}  // namespace ser

// Tiers follow from typed parameters and scene tags: each family's axes land in the tier the README promises,
// whatever the number of parts its names have.
#include <set>

#include <gtest/gtest.h>

#include "framework/core/tier.h"
#include "framework/scene/extreme_scenes.h"
#include "framework/scene/library.h"

namespace ser {
namespace {

const Scene* scene(const char* name) { return &sceneNamed(name); }

CaseParams hitObject(Stage stage, const char* sceneName) {
  return {.dialect = Dialect::Nv, .construct = "trace", .check = "instance_id", .stage = stage, .scene = scene(sceneName)};
}

TEST(Tier, ParsesTheThreeNamesOnly) {
  EXPECT_EQ(parseTier("smoke"), Tier::Smoke);
  EXPECT_EQ(parseTier("default"), Tier::Default);
  EXPECT_EQ(parseTier("full"), Tier::Full);
  EXPECT_FALSE(parseTier("Full"));
  EXPECT_FALSE(parseTier(""));
  EXPECT_STREQ(tierName(Tier::Default), "default");
}

TEST(Tier, SceneTagsAreTheSixSmokeScenesAndTheExtremeLibrary) {
  std::set<std::string> smoke, extreme, extremeLibrary;
  for (const Scene& s : sceneLibrary()) {
    if (s.smoke) smoke.insert(s.name);
    if (s.extreme) extreme.insert(s.name);
  }
  for (const Scene& s : extremeScenes()) extremeLibrary.insert(s.name);
  EXPECT_EQ(smoke, (std::set<std::string>{"single_triangle", "multi_instance", "aabb_spheres", "mixed_triangles_aabbs",
                                          "misses", "extreme_t_range"}));
  EXPECT_EQ(extreme, extremeLibrary);
  EXPECT_EQ(extreme.size(), 16u);
}

TEST(Tier, ScenesSplitIntoSmokeAndDefault) {
  const auto sceneCase = [](const char* name) { return tierOf(CaseParams{.root = Root::Scene, .scene = scene(name)}); };
  EXPECT_EQ(sceneCase("single_triangle"), Tier::Smoke);
  EXPECT_EQ(sceneCase("aabb_spheres"), Tier::Smoke);
  EXPECT_EQ(sceneCase("oblique_transformed"), Tier::Default);
  EXPECT_EQ(sceneCase("extreme_instance_scale_1e20"), Tier::Default);  // every scene is validated by default
  EXPECT_EQ(tierOf(CaseParams{.root = Root::Core, .family = "procedural_attributes", .check = "vec3"}), Tier::Smoke);
}

TEST(Tier, HitObjectFamiliesByStageAndScene) {
  EXPECT_EQ(tierOf(hitObject(Stage::Raygen, "multi_instance")), Tier::Smoke);
  EXPECT_EQ(tierOf(hitObject(Stage::ClosestHit, "multi_instance")), Tier::Default);
  EXPECT_EQ(tierOf(hitObject(Stage::Miss, "misses")), Tier::Default);
  EXPECT_EQ(tierOf(hitObject(Stage::Raygen, "facing_and_culling")), Tier::Default);
  EXPECT_EQ(tierOf(hitObject(Stage::Raygen, "extreme_t_range")), Tier::Smoke);  // smoke and extreme: smoke wins
  EXPECT_EQ(tierOf(hitObject(Stage::ClosestHit, "extreme_t_range")), Tier::Default);
  EXPECT_EQ(tierOf(hitObject(Stage::Raygen, "extreme_values")), Tier::Default);
  EXPECT_EQ(tierOf(hitObject(Stage::ClosestHit, "extreme_values")), Tier::Full);
  EXPECT_EQ(tierOf(hitObject(Stage::Miss, "watertight_cube")), Tier::Full);
  EXPECT_EQ(tierOf(hitObject(Stage::ClosestHit, "grazing_rays")), Tier::Full);
}

TEST(Tier, ReorderHintBitsAndLaunches) {
  const auto hint = [](uint32_t bits) {
    return tierOf(CaseParams{.dialect = Dialect::Ext, .family = "reorder.hint", .hintBits = bits, .check = "zero"});
  };
  for (uint32_t bits : {0, 1, 16, 32}) EXPECT_EQ(hint(bits), Tier::Smoke) << bits;
  for (uint32_t bits : {2, 3, 4, 8, 15, 17, 24, 31}) EXPECT_EQ(hint(bits), Tier::Default) << bits;
  for (uint32_t bits : {5, 9, 23, 30}) EXPECT_EQ(hint(bits), Tier::Full) << bits;
  EXPECT_EQ(tierOf(CaseParams{.dialect = Dialect::Nv, .family = "reorder.large_launch", .launch = 65536, .check = "per_lane"}),
            Tier::Default);
  EXPECT_EQ(tierOf(CaseParams{.dialect = Dialect::Nv, .family = "reorder.live_state", .check = "int64", .variant = "loop"}),
            Tier::Smoke);
  EXPECT_EQ(tierOf(CaseParams{.dialect = Dialect::Ext, .family = "launch_shape", .maxLaunch = true, .check = "wide_x"}),
            Tier::Full);
}

TEST(Tier, ACaseIsInTheLargestTierOfItsParameters) {
  CaseParams p{.dialect = Dialect::Nv, .family = "reorder.hit_object", .construct = "thread_hint", .hintBits = 16,
               .check = "per_lane", .scene = scene("multi_instance")};
  EXPECT_EQ(tierOf(p), Tier::Smoke);
  p.hintBits = 9;
  EXPECT_EQ(tierOf(p), Tier::Full);  // the bit count
  p.hintBits = 16;
  p.scene = scene("oblique_transformed");
  EXPECT_EQ(tierOf(p), Tier::Default);  // the scene
  p.stage = Stage::ClosestHit;
  p.scene = scene("extreme_values");
  EXPECT_EQ(tierOf(p), Tier::Full);  // the scene in that stage
}

// The positional parser this replaces read a sixth name part as the scene: a family with other shapes got the
// tier of whatever stood there. The tier now ignores how many parts the labels make.
TEST(Tier, TheNumberOfNamePartsDoesNotMatter) {
  for (const char* family : {"", "one", "one.two", "one.two.three.four.five"}) {
    CaseParams p{.dialect = Dialect::Ext, .family = family, .construct = "trace", .check = "a", .variant = "b"};
    EXPECT_EQ(tierOf(p), Tier::Smoke) << family;
    p.stage = Stage::ClosestHit;
    p.scene = scene("watertight_cube");
    EXPECT_EQ(tierOf(p), Tier::Full) << family;
    p.stage.reset();
    EXPECT_EQ(tierOf(p), Tier::Default) << family;
  }
}

}  // namespace
}  // namespace ser

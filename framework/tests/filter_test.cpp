#include <gtest/gtest.h>

#include "framework/core/filter.h"

namespace ser {
namespace {

TEST(Wildcard, MatchesLikeGoogleTest) {
  EXPECT_TRUE(wildcardMatch("*", ""));
  EXPECT_TRUE(wildcardMatch("ser.*", "ser.ext.query"));
  EXPECT_FALSE(wildcardMatch("ser.*", "core.smoke"));
  EXPECT_TRUE(wildcardMatch("ser.?xt.*", "ser.ext.a"));
  EXPECT_FALSE(wildcardMatch("ser.?xt.*", "ser.nv.a"));
  EXPECT_TRUE(wildcardMatch("*.raygen.*", "ser.ext.getters.t_max.raygen.quad"));
  EXPECT_FALSE(wildcardMatch("*.raygen", "ser.ext.getters.t_max.raygen.quad"));
  EXPECT_TRUE(wildcardMatch("a*b*c", "axxbyyc"));
  EXPECT_FALSE(wildcardMatch("a*b*c", "axxbyy"));
  EXPECT_FALSE(wildcardMatch("abc", "abcd"));
}

TEST(CaseFilter, PositiveAndNegativePatterns) {
  const CaseFilter f("ser.*:core.*-*.nv.*:core.smoke.b");
  EXPECT_TRUE(f.matches("ser.ext.query.x"));
  EXPECT_FALSE(f.matches("ser.nv.query.x"));
  EXPECT_TRUE(f.matches("core.smoke.a"));
  EXPECT_FALSE(f.matches("core.smoke.b"));
  EXPECT_FALSE(f.matches("scene.quad"));
}

TEST(CaseFilter, OnlyNegativeSelectsEverythingElse) {
  const CaseFilter f("-ser.*");
  EXPECT_TRUE(f.matches("core.smoke"));
  EXPECT_FALSE(f.matches("ser.ext.x"));
}

}  // namespace
}  // namespace ser

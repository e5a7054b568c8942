// Run tiers: how much of the case space a run takes, the trade between time and strength (README, "Tiers").
// A tier is a property of the case name, so ser-suite, ser-mutate and a farm's shards agree on it:
//   smoke    six scenes that between them have triangles, AABBs, both in one BLAS, instances with transforms,
//            misses and t-range edges (the scenes ser-mutate's smoke tier runs in CI); the
//            hit-object families only in ray generation; hint bit counts 0, 1, 16, 32; every small family.
//   default  every scene and stage, but the extreme scenes (extreme_*, degenerate, grazing, watertight) only in
//            ray generation (their numerics do not depend on the stage holding the hit object); hint bit
//            counts 0-4, 8, 15-17, 24, 31, 32.
//   full     everything.
// Each tier contains the smaller ones. Rays are never subsampled: a scene's cost is its pipeline, not its rays.
#pragma once

#include <optional>
#include <string>

namespace ser {

enum class Tier { Smoke = 0, Default = 1, Full = 2 };

// The smallest tier that holds the case.
Tier tierOf(const std::string& caseName);

// "smoke", "default", "full"; nothing for any other text.
std::optional<Tier> parseTier(const std::string& text);
const char* tierName(Tier tier);

inline bool inTier(const std::string& caseName, Tier tier) { return tierOf(caseName) <= tier; }

}  // namespace ser

// Which seeds the generated-program families run: the CI range unless SER_FUZZ_SEEDS=FIRST[:COUNT] (runner/run
// --fuzz, which checks the text before it sets it) names another. One definition for the families
// (cases/ser_fuzz.cpp) and the runner's --fuzz-coverage.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace ser::fuzz {

struct SeedRange {
  uint64_t first = 0, count = 0;
};

// The full tier's seeds: 1..5 compiled, 1..2,000 interpreted.
inline constexpr uint64_t kCiFirstSeed = 1, kCiCompiledSeeds = 5, kCiInterpretedSeeds = 2000;

// "FIRST" (COUNT 1) or "FIRST:COUNT", whole numbers, COUNT at least 1; nothing for any other text.
std::optional<SeedRange> parseSeedRange(std::string_view text);
// SER_FUZZ_SEEDS's range, or the CI range of ciSeeds seeds when it is unset or malformed.
SeedRange seedRange(uint64_t ciSeeds);

}  // namespace ser::fuzz

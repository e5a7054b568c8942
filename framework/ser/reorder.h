// Reorder without a hit object (shaders/ser_reorder.rgen): one dispatch of kReorderLaunch invocations, each
// writing its state before and after the reorder, side-effect counts and subgroup views; plus the CPU
// mirror of the state, so every word is checked bit-exactly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/ser/probe.h"
#include "shaders/hint_kind.h"
#include "shaders/ser_reorder.h"

namespace ser {

// Where and how reorderThread is called.
enum class ReorderShape {
  Hint,       // reorderThread(hint, bits) once, hint and bits from the case
  Loop,       // inside a loop of (i % 3) + 1 iterations
  Divergent,  // only in even invocations
  Repeated,   // three times in a row with different hints and bit counts
};
// The hint given (shaders/hint_kind.h): zero, all ones, only bits above the count (ignored), uniform, per lane.
enum class HintKind : uint32_t {
  Zero = kHintZero,
  AllOnes = kHintAllOnes,
  AboveBits = kHintAboveBits,
  Uniform = kHintUniform,
  PerLane = kHintPerLane,
};

const char* shapeName(ReorderShape s);  // "hint", "loop", "divergent_branch", "repeated"
const char* hintName(HintKind h);       // "zero", "all_ones", "above_bits", "uniform", "per_lane"

inline constexpr uint32_t kReorderLaunch = 256;  // invocations: several subgroups on every device
// The words per invocation (kReorderWords, kAfter, kWord*, kStateWords, ...): shaders/ser_reorder.h.

struct ReorderKey {
  Dialect dialect;
  ReorderShape shape;
  bool wide;  // also int64 and float64 state (needs shaderInt64 and shaderFloat64)
  uint32_t launch = kReorderLaunch;  // invocations (the large_launch cases: many more)
  std::string name() const;
};

struct ReorderResult {
  std::vector<uint32_t> words;  // kReorderWords per invocation
  uint32_t counter = 0;
  uint32_t launch = 0;  // invocations
};

// The pipeline's shader (for compile-only tests).
ShaderModule reorderShader(const ReorderKey& key);
// One dispatch per (key, hint kind, bits), cached in the session.
ReorderResult runReorder(Session& session, const ReorderKey& key, HintKind hint, uint32_t bits);

// The CPU mirror of ser_reorder.rgen's state: word k (< kStateWords) of invocation i.
uint32_t expectedStateWord(uint32_t i, uint32_t k, uint32_t launchSize);
// The number of reorders invocation i performs in `shape`.
uint32_t expectedReorders(ReorderShape shape, uint32_t i);

}  // namespace ser

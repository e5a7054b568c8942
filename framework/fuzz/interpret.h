// The fuzzer's expected results: the generated program run on the CPU, lane by lane, against the reference model
// (the fuzz scene's outcomes of each lane's rays), every word the GPU wrote checked under the source that decides
// it. Where a text leaves an outcome open (SkipClosestHitShader on a traced object executed apart from its trace),
// the interpreter follows the outcome the implementation chose, as expectationFor does for ambiguous rays.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/compare/error_stats.h"
#include "framework/compare/expectations.h"
#include "framework/fuzz/program.h"

namespace ser::fuzz {

// `out` holds kFuzzLanes * p.wordsPerLane words as the program left them. raygen false: the program ran in a
// closest-hit or miss shader, encoded without reorders (bytecode.h encode), its fused forms as their parts.
// queries false: EXT's record-from-query ran as the trace of its ray (a device without ray queries), as NV's does.
void checkProgram(const Program& p, Dialect d, const std::vector<uint32_t>& out, Expectations& e, ErrorStats& stats,
                  bool raygen = true, bool queries = true);

}  // namespace ser::fuzz

// What generated programs exercise, counted (issue 28's coverage report: runner/run --fuzz-coverage): statement
// kinds, getters, reorder forms and hint bit counts, conditions, ray flag bits of the lanes' rays, and the SPIR-V
// instructions each dialect's form of the program holds, against every SER instruction of that dialect.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "framework/core/case_params.h"
#include "framework/fuzz/program.h"

namespace ser::fuzz {

// Static counts, by name: "op.trace", "getter.hit_kind", "flag.0x8u", "reorder.bits_16", "if.lane_mod",
// "instruction.OpHitObjectTraceRayEXT" (once per statement that compiles to it; loops unrolled for rays only).
void countCoverage(const Program& p, Dialect d, std::map<std::string, uint64_t>& counts);

// Every instruction of the dialect's SER extension (SPIRV-Headers' names: OpHitObject*, OpReorderThread* of
// SPV_EXT_shader_invocation_reorder or SPV_NV_shader_invocation_reorder), and those of them the generator never
// makes, with why.
std::vector<std::string> serInstructions(Dialect d);
const std::map<std::string, std::string>& notGenerated(Dialect d);

// The report runner/run --fuzz-coverage prints: every counter summed over seeds first..first+count-1 in both
// dialects, then each dialect's SER instructions with their counts ("never" for those not generated, and why).
std::string coverageReport(uint64_t first, uint64_t count);

}  // namespace ser::fuzz

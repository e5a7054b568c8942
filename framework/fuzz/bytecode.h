// The fuzzer's interpreted form: a generated program (program.h) as instructions of shaders/fuzz_vm.h, which one
// fixed shader (shaders/fuzz_vm.rgen) runs, many programs a dispatch. The same program as fuzz.rgen's compiled
// body, statement for statement: the same rays and words, so interpret.h checks both alike. Compiling a program
// costs lavapipe seconds a trace site; interpreting costs one pipeline for every program.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "framework/core/case_params.h"
#include "framework/fuzz/program.h"

namespace ser::fuzz {

// p's instructions in d (NV: the fused forms as their parts, no set-index, no ray-flags getter), ending in kVmEnd;
// kFuzzVmWords words each. Jump targets are relative to the program's first instruction. Outside ray generation
// (raygen false: the program runs in a closest-hit or miss shader) no reorder: reorderThread goes, and the fused
// forms become their trace and execute (the reorder instructions are ray generation's alone).
std::vector<uint32_t> encode(const Program& p, Dialect d, bool raygen = true);

// The instructions a lane executes, in order, when the encoded program runs (a CPU walk of the instructions as
// fuzz_vm.rgen walks them): opcode, object, and the absolute ray slot and first word (kVmNoWord where none).
// tracedIsHit(slot) says whether a trace of the lane's ray `slot` hits (and so whether NV record-hit had a hit to
// record there), which the conditions read. For tests.
struct Step {
  uint32_t op, object, ray, word;
  bool operator==(const Step&) const = default;
};
std::vector<Step> walkEncoded(const std::vector<uint32_t>& code, Dialect d, const std::vector<uint32_t>& control,
                              uint32_t lane, const std::function<bool(uint32_t)>& tracedIsHit);

}  // namespace ser::fuzz

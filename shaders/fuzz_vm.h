// The fuzzer's interpreted form (framework/fuzz/bytecode.h): one fixed ray-generation shader (fuzz_vm.rgen) runs
// many generated programs in one dispatch, each encoded as instructions of kFuzzVmWords words. Lane
// gl_LaunchIDEXT.x of program gl_LaunchIDEXT.y. Shared by the shader and the C++ encoder.
#ifndef SER_FUZZ_VM_H
#define SER_FUZZ_VM_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

SER_CONST uint kFuzzVmWords = 16u;      // words of one instruction
SER_CONST uint kFuzzVmMaxSteps = 4096u;  // a bound no generated program reaches (its loops are bounded)

// Opcodes (word 0).
SER_CONST uint kVmEnd = 0u;
SER_CONST uint kVmRecordEmpty = 1u;
SER_CONST uint kVmTrace = 2u;           // word 15: the trace payload's word 0 goes there, unless kVmNoWord
SER_CONST uint kVmRecordMiss = 3u;
SER_CONST uint kVmSetIndex = 4u;        // EXT only
SER_CONST uint kVmGet = 5u;
SER_CONST uint kVmReorder = 6u;
SER_CONST uint kVmExecute = 7u;         // then the payload's words at word 15
SER_CONST uint kVmReorderExecute = 8u;  // EXT only (NV: kVmReorder, kVmExecute)
SER_CONST uint kVmTraceReorderExecute = 9u;  // EXT only (NV: kVmTrace, kVmReorder, kVmExecute)
SER_CONST uint kVmSetPayload = 10u;
SER_CONST uint kVmIf = 11u;             // word 14: where to go when the condition is false
SER_CONST uint kVmJump = 12u;           // word 14: the target
SER_CONST uint kVmLoop = 13u;           // words 7-10: count, divergent, body rays, body words; 14, 15: ray, word
SER_CONST uint kVmLoopEnd = 14u;        // word 14: the loop body's first instruction
SER_CONST uint kVmRecordHit = 15u;      // NV record-hit (word 7: 0, or the index's xor: WithIndex); EXT: trace, set-index
SER_CONST uint kVmRecordFromQuery = 16u;  // EXT record-from-query of a query confirming every triangle; NV: trace

SER_CONST uint kVmNoWord = 0xFFFFFFFFu;

// Word offsets of an instruction.
SER_CONST uint kVmOp = 0u;
SER_CONST uint kVmObject = 1u;
SER_CONST uint kVmPayload = 2u;
SER_CONST uint kVmSelect = 3u;     // the getter, the reorder form or the condition
SER_CONST uint kVmHint = 4u;       // the hint expression
SER_CONST uint kVmHintValue = 5u;
SER_CONST uint kVmBits = 6u;
SER_CONST uint kVmValue = 7u;      // set-index xor, set-payload word, condition operand A, loop count
SER_CONST uint kVmLiteral = 8u;    // literal argument bits, condition operand B, loop divergence
SER_CONST uint kVmArgs = 9u;       // 9-13: flags, cull mask, SBT offset, SBT stride, miss index; loop body rays, words
SER_CONST uint kVmRay = 14u;       // the ray slot; the jump target
SER_CONST uint kVmWord = 15u;      // the first output word

// One program of a batch.
struct FuzzVmProgram {
  uint code;         // its first instruction, in instructions
  uint rays;         // its first ray
  uint outWord;      // its first output word
  uint control;      // its first control word (4)
  uint raysPerLane;
  uint wordsPerLane;
  uint p0;           // payload p0's word 0 (word k: p0 + k * 0x01000193)
  uint p1;
  uint pt0;          // pt
  uint pt1;
};

SER_SHARED_END
#endif  // SER_FUZZ_VM_H

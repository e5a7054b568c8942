// Operand classification from the SPIR-V grammar (generated table): which words of an instruction are ids,
// literals, strings or enums, including enum parameters (Decoration BuiltIn, MemoryAccess Aligned, ...).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

namespace serlayer::spirv {

enum class Role : uint8_t { ResultType, Result, Id, Literal, String, Enum };

// The opcode's name ("OpTraceRayKHR"), or "Op<number>" for an opcode the grammar lacks.
std::string opcodeName(uint32_t opcode);
bool knownOpcode(uint32_t opcode);
// Whether the opcode has a result type / result id operand (the first / first-or-second operand word).
bool hasResultType(uint32_t opcode);
bool hasResult(uint32_t opcode);

// Calls visit(wordIndex, role) for every operand word (words exclude the opcode/length word).
// OpSwitch case literals are taken as one word each (a 64-bit selector is misclassified: not supported);
// OpConstant/OpSpecConstant values take the remaining words. Throws std::runtime_error for an unknown opcode
// or words the grammar does not describe.
void walkOperands(uint32_t opcode, std::span<const uint32_t> words,
                  const std::function<void(size_t, Role)>& visit);

}  // namespace serlayer::spirv

// The shape of the table grammar_gen writes from spirv.core.grammar.json. Internal to grammar.cpp.
#pragma once

#include <cstddef>
#include <cstdint>

namespace serlayer::spirv::grammar {

enum class Category : uint8_t {
  ResultType,
  Result,
  Id,
  Literal,               // one word
  LiteralString,         // nul-terminated, word-padded
  LiteralContextNumber,  // width from the result type: always the last operand, takes the rest
  SpecConstantOpcode,    // OpSpecConstantOp: the operands of the named opcode follow
  ValueEnum,
  BitEnum,
  Composite,  // a pair of base kinds (kParams[first], kParams[first + 1])
};

struct KindDesc {
  const char* name;
  Category category;
  uint32_t first;  // enumerants (enums) or base kinds (composites)
  uint32_t count;
  bool composite;
};
struct EnumerantDesc {
  uint32_t value;
  uint32_t firstParam;  // kParams: kinds of the enumerant's parameters
  uint32_t paramCount;
  const char* name;
};
struct OperandDesc {
  uint16_t kind;
  char quantifier;  // ' ' exactly one, '?' optional, '*' any number
};
struct InstructionDesc {
  uint32_t opcode;
  const char* name;
  uint32_t firstOperand;
  uint32_t operandCount;
};

extern const KindDesc kKinds[];
extern const size_t kKindCount;
extern const EnumerantDesc kEnumerants[];
extern const uint16_t kParams[];
extern const OperandDesc kOperands[];
extern const InstructionDesc kInstructions[];
extern const size_t kInstructionCount;

}  // namespace serlayer::spirv::grammar

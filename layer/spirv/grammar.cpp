#include "layer/spirv/grammar.h"

#include <algorithm>
#include <stdexcept>

#include "layer/spirv/grammar_table.h"

namespace serlayer::spirv {
namespace {

using namespace grammar;

const InstructionDesc* find(uint32_t opcode) {
  // The grammar lists instructions by ascending opcode.
  const InstructionDesc* end = kInstructions + kInstructionCount;
  const InstructionDesc* it = std::lower_bound(kInstructions, end, opcode,
                                               [](const InstructionDesc& d, uint32_t op) { return d.opcode < op; });
  return it != end && it->opcode == opcode ? it : nullptr;
}

const InstructionDesc& require(uint32_t opcode) {
  const InstructionDesc* d = find(opcode);
  if (!d) throw std::runtime_error("SPIR-V opcode " + std::to_string(opcode) + " is not in the grammar");
  return *d;
}

struct Walker {
  std::span<const uint32_t> words;
  const std::function<void(size_t, Role)>& visit;
  size_t w = 0;

  bool more() const { return w < words.size(); }

  void need() const {
    if (!more()) throw std::runtime_error("SPIR-V instruction ends inside an operand");
  }

  void enumParams(const KindDesc& k, uint32_t value) {
    for (uint32_t i = 0; i < k.count; ++i) {
      const EnumerantDesc& e = kEnumerants[k.first + i];
      if (e.value == value) {
        for (uint32_t p = 0; p < e.paramCount; ++p) kind(kParams[e.firstParam + p]);
        return;
      }
    }
  }

  void kind(uint16_t kindIndex) {
    const KindDesc& k = kKinds[kindIndex];
    switch (k.category) {
      case Category::ResultType: need(); visit(w++, Role::ResultType); return;
      case Category::Result: need(); visit(w++, Role::Result); return;
      case Category::Id: need(); visit(w++, Role::Id); return;
      case Category::Literal: need(); visit(w++, Role::Literal); return;
      case Category::LiteralString: {
        need();
        for (;;) {
          need();
          const uint32_t word = words[w];
          visit(w++, Role::String);
          if ((word & 0xFF000000u) == 0 || (word & 0xFF0000u) == 0 || (word & 0xFF00u) == 0 || (word & 0xFFu) == 0)
            return;
        }
      }
      case Category::LiteralContextNumber:
        while (more()) visit(w++, Role::Literal);
        return;
      case Category::SpecConstantOpcode: {
        need();
        const uint32_t op = words[w];
        visit(w++, Role::Literal);
        const InstructionDesc& d = require(op);
        for (uint32_t i = 0; i < d.operandCount; ++i) {
          const OperandDesc& o = kOperands[d.firstOperand + i];
          const Category c = kKinds[o.kind].category;
          if (c == Category::ResultType || c == Category::Result) continue;  // the outer instruction's
          operand(o);
        }
        return;
      }
      case Category::ValueEnum: {
        need();
        const uint32_t value = words[w];
        visit(w++, Role::Enum);
        enumParams(k, value);
        return;
      }
      case Category::BitEnum: {
        need();
        const uint32_t mask = words[w];
        visit(w++, Role::Enum);
        // Parameters follow in the order of ascending bits (SPIR-V spec 2.2.2, "Operands").
        for (uint32_t bit = 0; bit < 32; ++bit)
          if (mask & (1u << bit)) enumParams(k, 1u << bit);
        return;
      }
      case Category::Composite:
        for (uint32_t i = 0; i < k.count; ++i) kind(kParams[k.first + i]);
        return;
    }
  }

  void operand(const OperandDesc& o) {
    if (o.quantifier == '*') {
      while (more()) kind(o.kind);
    } else if (o.quantifier == '?') {
      if (more()) kind(o.kind);
    } else {
      kind(o.kind);
    }
  }
};

}  // namespace

std::string opcodeName(uint32_t opcode) {
  const InstructionDesc* d = find(opcode);
  return d ? d->name : "Op" + std::to_string(opcode);
}

bool knownOpcode(uint32_t opcode) { return find(opcode) != nullptr; }

bool hasResultType(uint32_t opcode) {
  const InstructionDesc* d = find(opcode);
  return d && d->operandCount > 0 && kKinds[kOperands[d->firstOperand].kind].category == Category::ResultType;
}

bool hasResult(uint32_t opcode) {
  const InstructionDesc* d = find(opcode);
  if (!d) return false;
  for (uint32_t i = 0; i < d->operandCount && i < 2; ++i)
    if (kKinds[kOperands[d->firstOperand + i].kind].category == Category::Result) return true;
  return false;
}

void walkOperands(uint32_t opcode, std::span<const uint32_t> words, const std::function<void(size_t, Role)>& visit) {
  const InstructionDesc& d = require(opcode);
  Walker walker{words, visit};
  for (uint32_t i = 0; i < d.operandCount; ++i) walker.operand(kOperands[d.firstOperand + i]);
  if (walker.more())
    throw std::runtime_error(std::string(d.name) + " has " + std::to_string(words.size() - walker.w) +
                             " operand words the grammar does not describe");
}

}  // namespace serlayer::spirv

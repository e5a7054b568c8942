// A word-level SPIR-V module: the logical-layout sections (SPIR-V spec 2.4) as instruction lists, and
// functions as blocks. Parsing then emitting gives the same words.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace serlayer::spirv {

struct ParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Instruction {
  uint32_t opcode = 0;
  std::vector<uint32_t> ops;  // operand words, without the opcode/word-count word

  Instruction() = default;
  Instruction(uint32_t op, std::vector<uint32_t> operands) : opcode(op), ops(std::move(operands)) {}

  uint32_t resultId() const;  // 0 when the opcode has no result
  uint32_t typeId() const;    // 0 when the opcode has no result type
  // Calls f(word) for every id operand (result type and result included when `withResult`).
  void forEachId(const std::function<void(uint32_t&)>& f, bool withResult = true);
  void forEachId(const std::function<void(uint32_t)>& f, bool withResult = true) const;
  std::string name() const;  // opcode name
};

// Encodes a literal string operand (nul-terminated, padded to a word).
std::vector<uint32_t> encodeString(std::string_view s);
// Decodes the literal string starting at ops[at].
std::string decodeString(std::span<const uint32_t> ops, size_t at);

struct Block {
  Instruction label;              // OpLabel
  std::vector<Instruction> body;  // up to and including the terminator
  uint32_t id() const { return label.ops[0]; }
};

struct Function {
  Instruction def;  // OpFunction
  std::vector<Instruction> params;
  std::vector<Block> blocks;
  Instruction end;  // OpFunctionEnd
  uint32_t id() const { return def.ops[1]; }
};

struct Module {
  uint32_t version = 0x10500, generator = 0, bound = 1, schema = 0;
  std::vector<Instruction> capabilities, extensions, imports;
  std::vector<Instruction> memoryModel;  // exactly one
  std::vector<Instruction> entryPoints, executionModes, debug, annotations, globals;
  std::vector<Function> functions;

  static Module parse(std::span<const uint32_t> words);
  std::vector<uint32_t> emit() const;

  uint32_t newId() { return bound++; }
  // Every instruction, in module order (functions: OpFunction, parameters, labels, bodies, OpFunctionEnd).
  void forEach(const std::function<void(Instruction&)>& f);
  void forEach(const std::function<void(const Instruction&)>& f) const;
};

}  // namespace serlayer::spirv

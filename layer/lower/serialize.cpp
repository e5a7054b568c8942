#include "layer/lower/serialize.h"

#include <spirv/unified1/spirv.hpp11>

#include "layer/lower/context.h"

namespace serlayer::lower {

using spv::Op;

namespace {

const Instruction& typeDef(const Builder& b, uint32_t type, const std::string& opName) {
  const Instruction* d = b.def(type);
  if (!d) fail(opName, "type %" + std::to_string(type) + " is not declared");
  return *d;
}

uint32_t arrayLength(const Builder& b, const Instruction& arr, const std::string& opName) {
  uint32_t n = 0;
  if (!b.isConstant(arr.ops[2], &n)) fail(opName, "array length is not a 32-bit integer constant");
  return n;
}

std::string typeName(uint32_t opcode) { return spirv::Instruction(opcode, {}).name(); }

}  // namespace

uint32_t wordCount(const Builder& b, uint32_t type, const std::string& opName) {
  const Instruction& t = typeDef(b, type, opName);
  switch (Op(t.opcode)) {
    case Op::OpTypeInt:
    case Op::OpTypeFloat:
      if (t.ops[1] != 32) fail(opName, std::to_string(t.ops[1]) + "-bit attribute members are not supported");
      return 1;
    case Op::OpTypeVector:
    case Op::OpTypeMatrix: return t.ops[2] * wordCount(b, t.ops[1], opName);
    case Op::OpTypeArray: return arrayLength(b, t, opName) * wordCount(b, t.ops[1], opName);
    case Op::OpTypeStruct: {
      uint32_t n = 0;
      for (size_t i = 1; i < t.ops.size(); ++i) n += wordCount(b, t.ops[i], opName);
      return n;
    }
    case Op::OpTypeBool: fail(opName, "bool attribute members have no defined bit pattern");
    default: fail(opName, "cannot serialize a value of type " + typeName(t.opcode));
  }
}

std::vector<uint32_t> serialize(Emitter& e, uint32_t value, uint32_t type, const std::string& opName) {
  Builder& b = e.b();
  const Instruction t = typeDef(b, type, opName);
  std::vector<uint32_t> out;
  auto part = [&](uint32_t index, uint32_t partType) {
    const auto sub = serialize(e, e.extract(partType, value, {index}), partType, opName);
    out.insert(out.end(), sub.begin(), sub.end());
  };
  switch (Op(t.opcode)) {
    case Op::OpTypeInt:
    case Op::OpTypeFloat:
      wordCount(b, type, opName);
      out.push_back(e.bitcast(b.tU32(), value));
      break;
    case Op::OpTypeVector:
    case Op::OpTypeMatrix:
      for (uint32_t i = 0; i < t.ops[2]; ++i) part(i, t.ops[1]);
      break;
    case Op::OpTypeArray:
      for (uint32_t i = 0, n = arrayLength(b, t, opName); i < n; ++i) part(i, t.ops[1]);
      break;
    case Op::OpTypeStruct:
      for (size_t i = 1; i < t.ops.size(); ++i) part(uint32_t(i - 1), t.ops[i]);
      break;
    default: wordCount(b, type, opName);  // throws with the reason
  }
  return out;
}

uint32_t deserialize(Emitter& e, const std::vector<uint32_t>& words, size_t& pos, uint32_t type,
                     const std::string& opName) {
  Builder& b = e.b();
  const Instruction t = typeDef(b, type, opName);
  std::vector<uint32_t> parts;
  switch (Op(t.opcode)) {
    case Op::OpTypeInt:
    case Op::OpTypeFloat:
      wordCount(b, type, opName);
      if (pos >= words.size()) fail(opName, "value is larger than the words that hold it");
      return e.bitcast(type, words[pos++]);
    case Op::OpTypeVector:
    case Op::OpTypeMatrix:
      for (uint32_t i = 0; i < t.ops[2]; ++i) parts.push_back(deserialize(e, words, pos, t.ops[1], opName));
      break;
    case Op::OpTypeArray:
      for (uint32_t i = 0, n = arrayLength(b, t, opName); i < n; ++i)
        parts.push_back(deserialize(e, words, pos, t.ops[1], opName));
      break;
    case Op::OpTypeStruct:
      for (size_t i = 1; i < t.ops.size(); ++i) parts.push_back(deserialize(e, words, pos, t.ops[i], opName));
      break;
    default: wordCount(b, type, opName);
  }
  return e.construct(type, parts);
}

uint32_t convert(Emitter& e, uint32_t value, uint32_t from, uint32_t to, const std::string& opName) {
  if (from == to) return value;
  Builder& b = e.b();
  const Instruction f = typeDef(b, from, opName), t = typeDef(b, to, opName);
  if ((f.opcode == uint32_t(Op::OpTypeInt) || f.opcode == uint32_t(Op::OpTypeFloat)) &&
      (t.opcode == uint32_t(Op::OpTypeInt) || t.opcode == uint32_t(Op::OpTypeFloat)) && f.ops[1] == t.ops[1])
    return e.bitcast(to, value);
  // mat4x3 (4 columns of vec3) to mat3x4: the transposed built-in (gl_ObjectToWorld3x4EXT).
  if (f.opcode == uint32_t(Op::OpTypeMatrix) && t.opcode == uint32_t(Op::OpTypeMatrix) && f.ops[2] != t.ops[2])
    return e.op(uint32_t(Op::OpTranspose), to, {value});
  if (f.opcode == t.opcode && f.ops.size() == t.ops.size()) {
    std::vector<uint32_t> parts;
    auto elems = [&](uint32_t n, uint32_t fe, uint32_t te) {
      for (uint32_t i = 0; i < n; ++i) parts.push_back(convert(e, e.extract(fe, value, {i}), fe, te, opName));
    };
    switch (Op(f.opcode)) {
      case Op::OpTypeVector:
      case Op::OpTypeMatrix:
        if (f.ops[2] == t.ops[2]) {
          elems(f.ops[2], f.ops[1], t.ops[1]);
          return e.construct(to, parts);
        }
        break;
      case Op::OpTypeArray: {
        const uint32_t n = arrayLength(b, f, opName);
        if (n == arrayLength(b, t, opName)) {
          elems(n, f.ops[1], t.ops[1]);
          return e.construct(to, parts);
        }
        break;
      }
      case Op::OpTypeStruct:
        for (size_t i = 1; i < f.ops.size(); ++i)
          parts.push_back(convert(e, e.extract(f.ops[i], value, {uint32_t(i - 1)}), f.ops[i], t.ops[i], opName));
        return e.construct(to, parts);
      default: break;
    }
  }
  fail(opName, "result type does not match the hit object's value (" + typeName(f.opcode) + " vs " +
                   typeName(t.opcode) + ")");
}

uint32_t wordsToArray(Emitter& e, std::vector<uint32_t> words, uint32_t n, uint32_t arrayType,
                      const std::string& opName) {
  if (words.size() > n)
    fail(opName, "attribute type takes " + std::to_string(words.size() * 4) + " bytes, over the " +
                     std::to_string(n * 4) + " the hit object holds");
  while (words.size() < n) words.push_back(e.b().cU32(0));
  return e.construct(arrayType, words);
}

}  // namespace serlayer::lower

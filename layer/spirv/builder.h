// Making new types, constants, globals and instructions in a Module: types that SPIR-V requires to be unique
// (scalars, vectors, matrices, pointers, function types) are found or added once; arrays and structs the
// builder makes are its own (fresh, so no application decoration such as ArrayStride leaks onto them).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "layer/spirv/module.h"

namespace serlayer::spirv {

class Builder {
 public:
  explicit Builder(Module& m);
  Module& module() { return m_; }
  uint32_t newId() { return m_.newId(); }

  // Types.
  uint32_t tVoid();
  uint32_t tBool();
  uint32_t tInt(uint32_t width, bool isSigned);
  uint32_t tU32() { return tInt(32, false); }
  uint32_t tI32() { return tInt(32, true); }
  uint32_t tF32();
  uint32_t tVec(uint32_t component, uint32_t n);
  uint32_t tMat(uint32_t column, uint32_t n);
  uint32_t tPtr(uint32_t storageClass, uint32_t pointee);
  uint32_t tFn(uint32_t ret, const std::vector<uint32_t>& params);
  uint32_t tAccelerationStructure();
  uint32_t tArray(uint32_t element, uint32_t length);  // the builder's own (cached per element/length)
  uint32_t tRuntimeArrayFresh(uint32_t element);
  uint32_t tStructFresh(const std::vector<uint32_t>& members);

  // Constants (found among the module's OpConstant* or added).
  uint32_t cU32(uint32_t v);
  uint32_t cI32(int32_t v);
  uint32_t cF32(float v);
  uint32_t cBool(bool v);
  uint32_t cNull(uint32_t type);
  uint32_t cComposite(uint32_t type, const std::vector<uint32_t>& parts);

  // Globals and annotations.
  uint32_t variable(uint32_t ptrType, uint32_t storageClass);  // a global OpVariable
  void decorate(uint32_t target, uint32_t decoration, const std::vector<uint32_t>& literals = {});
  void memberDecorate(uint32_t type, uint32_t member, uint32_t decoration, const std::vector<uint32_t>& literals = {});
  void name(uint32_t id, const std::string& n);
  void addGlobal(Instruction inst);
  uint32_t importGlsl450();  // the GLSL.std.450 import (found or added)

  // What is known about ids.
  const Instruction* def(uint32_t id) const;  // defining instruction of a global, type or constant; else null
  uint32_t typeOf(uint32_t value) const;      // result type of any value the module or the builder defined
  void noteResult(const Instruction& inst);   // record a new instruction's result (Emitter calls it)
  bool isConstant(uint32_t id, uint32_t* value = nullptr) const;  // a 32-bit integer OpConstant
  uint32_t pointee(uint32_t ptrType) const;
  uint32_t storageClassOf(uint32_t ptrType) const;
  uint32_t decorationValue(uint32_t target, uint32_t decoration, bool* found) const;
  bool hasDecoration(uint32_t target, uint32_t decoration) const;

 private:
  uint32_t uniqueType(uint32_t opcode, const std::vector<uint32_t>& operands);  // operands without the result
  uint32_t constant(uint32_t type, uint32_t opcode, const std::vector<uint32_t>& operands);

  Module& m_;
  std::unordered_map<uint32_t, size_t> globalIndex_;  // id -> index in m_.globals
  std::unordered_map<uint32_t, uint32_t> typeOf_;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> arrays_;
  uint32_t glsl450_ = 0;
};

// Appends instructions to one list (a block body, or a replacement sequence for one instruction).
class Emitter {
 public:
  Emitter(Builder& b, std::vector<Instruction>& out) : b_(b), out_(&out) {}
  Builder& b() { return b_; }
  // An instruction with a result type and a new result id; returns the id.
  uint32_t op(uint32_t opcode, uint32_t type, const std::vector<uint32_t>& operands);
  // An instruction without result.
  void op0(uint32_t opcode, const std::vector<uint32_t>& operands);
  void retarget(std::vector<Instruction>& out) { out_ = &out; }

  // Shorthands.
  uint32_t load(uint32_t type, uint32_t ptr, std::vector<uint32_t> memoryOperands = {});
  void store(uint32_t ptr, uint32_t value, std::vector<uint32_t> memoryOperands = {});
  uint32_t chain(uint32_t ptrType, uint32_t base, const std::vector<uint32_t>& indices);
  uint32_t extract(uint32_t type, uint32_t composite, const std::vector<uint32_t>& indices);
  uint32_t construct(uint32_t type, const std::vector<uint32_t>& parts);
  uint32_t bitcast(uint32_t type, uint32_t v);
  uint32_t iadd(uint32_t a, uint32_t c);  // uint
  uint32_t imul(uint32_t a, uint32_t c);  // uint
  uint32_t band(uint32_t a, uint32_t c);  // uint
  uint32_t ieq(uint32_t a, uint32_t c);
  uint32_t ult(uint32_t a, uint32_t c);
  uint32_t select(uint32_t type, uint32_t cond, uint32_t a, uint32_t c);
  uint32_t call(uint32_t ret, uint32_t fn, const std::vector<uint32_t>& args);
  uint32_t glsl(uint32_t type, uint32_t instruction, const std::vector<uint32_t>& args);

 private:
  Builder& b_;
  std::vector<Instruction>* out_;
};

// A new function appended to the module, with structured control flow built from scratch.
class FunctionBuilder {
 public:
  FunctionBuilder(Builder& b, uint32_t ret, const std::vector<uint32_t>& params, const std::string& name);
  uint32_t id() const { return id_; }
  uint32_t param(size_t i) const { return params_[i]; }
  Emitter& e() { return e_; }
  Builder& b() { return b_; }
  uint32_t newLabel() { return b_.newId(); }
  void begin(uint32_t label);  // starts a block (the previous one must be terminated)
  // A Function-storage variable (placed in the entry block).
  uint32_t localVar(uint32_t type);
  // if (cond) then() [else otherwise()]: both parts fall through to a merge block unless they return.
  void ifThen(uint32_t cond, const std::function<void()>& then, const std::function<void()>& otherwise = {});
  // while (cond()) body(): cond is emitted in the loop header's check block.
  void loop(const std::function<uint32_t()>& cond, const std::function<void()>& body);
  void ret(uint32_t value = 0);
  bool terminated() const;
  void finish();  // appends the function to the module

 private:
  Builder& b_;
  Function fn_;
  uint32_t id_;
  std::vector<uint32_t> params_;
  std::vector<Instruction> locals_;
  Emitter e_;
  size_t cur_ = 0;
};

}  // namespace serlayer::spirv

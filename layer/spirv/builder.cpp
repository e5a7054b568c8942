#include "layer/spirv/builder.h"

#include <cstring>
#include <deque>
#include <stdexcept>

#include <spirv/unified1/GLSL.std.450.h>
#include <spirv/unified1/spirv.hpp11>

namespace serlayer::spirv {

using spv::Op;

Builder::Builder(Module& m) : m_(m) {
  for (size_t i = 0; i < m_.globals.size(); ++i)
    if (uint32_t r = m_.globals[i].resultId()) globalIndex_[r] = i;
  m_.forEach([&](const Instruction& i) { noteResult(i); });
  for (const Instruction& i : m_.imports)
    if (decodeString(i.ops, 1) == "GLSL.std.450") glsl450_ = i.ops[0];
}

void Builder::noteResult(const Instruction& inst) {
  if (uint32_t r = inst.resultId()) typeOf_[r] = inst.typeId();
}

const Instruction* Builder::def(uint32_t id) const {
  auto it = globalIndex_.find(id);
  return it == globalIndex_.end() ? nullptr : &m_.globals[it->second];
}

uint32_t Builder::typeOf(uint32_t value) const {
  auto it = typeOf_.find(value);
  return it == typeOf_.end() ? 0 : it->second;
}

void Builder::addGlobal(Instruction inst) {
  noteResult(inst);
  if (uint32_t r = inst.resultId()) globalIndex_[r] = m_.globals.size();
  m_.globals.push_back(std::move(inst));
}

uint32_t Builder::uniqueType(uint32_t opcode, const std::vector<uint32_t>& operands) {
  for (const Instruction& g : m_.globals)
    if (g.opcode == opcode && g.ops.size() == operands.size() + 1 &&
        std::equal(operands.begin(), operands.end(), g.ops.begin() + 1))
      return g.ops[0];
  const uint32_t id = newId();
  std::vector<uint32_t> ops = {id};
  ops.insert(ops.end(), operands.begin(), operands.end());
  addGlobal({opcode, ops});
  return id;
}

uint32_t Builder::tVoid() { return uniqueType(uint32_t(Op::OpTypeVoid), {}); }
uint32_t Builder::tBool() { return uniqueType(uint32_t(Op::OpTypeBool), {}); }
uint32_t Builder::tInt(uint32_t w, bool s) { return uniqueType(uint32_t(Op::OpTypeInt), {w, s ? 1u : 0u}); }
uint32_t Builder::tF32() { return uniqueType(uint32_t(Op::OpTypeFloat), {32}); }
uint32_t Builder::tVec(uint32_t c, uint32_t n) { return uniqueType(uint32_t(Op::OpTypeVector), {c, n}); }
uint32_t Builder::tMat(uint32_t c, uint32_t n) { return uniqueType(uint32_t(Op::OpTypeMatrix), {c, n}); }
uint32_t Builder::tPtr(uint32_t sc, uint32_t t) { return uniqueType(uint32_t(Op::OpTypePointer), {sc, t}); }
uint32_t Builder::tFn(uint32_t ret, const std::vector<uint32_t>& params) {
  std::vector<uint32_t> ops = {ret};
  ops.insert(ops.end(), params.begin(), params.end());
  return uniqueType(uint32_t(Op::OpTypeFunction), ops);
}

uint32_t Builder::tAccelerationStructure() {
  return uniqueType(uint32_t(Op::OpTypeAccelerationStructureKHR), {});
}

uint32_t Builder::tArray(uint32_t element, uint32_t length) {
  auto key = std::make_pair(element, length);
  if (auto it = arrays_.find(key); it != arrays_.end()) return it->second;
  const uint32_t id = newId(), len = cU32(length);
  addGlobal({uint32_t(Op::OpTypeArray), {id, element, len}});
  return arrays_[key] = id;
}

uint32_t Builder::tRuntimeArrayFresh(uint32_t element) {
  const uint32_t id = newId();
  addGlobal({uint32_t(Op::OpTypeRuntimeArray), {id, element}});
  return id;
}

uint32_t Builder::tStructFresh(const std::vector<uint32_t>& members) {
  const uint32_t id = newId();
  std::vector<uint32_t> ops = {id};
  ops.insert(ops.end(), members.begin(), members.end());
  addGlobal({uint32_t(Op::OpTypeStruct), ops});
  return id;
}

uint32_t Builder::constant(uint32_t type, uint32_t opcode, const std::vector<uint32_t>& operands) {
  for (const Instruction& g : m_.globals)
    if (g.opcode == opcode && g.ops[0] == type && g.ops.size() == operands.size() + 2 &&
        std::equal(operands.begin(), operands.end(), g.ops.begin() + 2))
      return g.ops[1];
  const uint32_t id = newId();
  std::vector<uint32_t> ops = {type, id};
  ops.insert(ops.end(), operands.begin(), operands.end());
  addGlobal({opcode, ops});
  return id;
}

uint32_t Builder::cU32(uint32_t v) { return constant(tU32(), uint32_t(Op::OpConstant), {v}); }
uint32_t Builder::cI32(int32_t v) { return constant(tI32(), uint32_t(Op::OpConstant), {uint32_t(v)}); }
uint32_t Builder::cF32(float v) {
  uint32_t w;
  std::memcpy(&w, &v, 4);
  return constant(tF32(), uint32_t(Op::OpConstant), {w});
}
uint32_t Builder::cBool(bool v) {
  return constant(tBool(), uint32_t(v ? Op::OpConstantTrue : Op::OpConstantFalse), {});
}
uint32_t Builder::cNull(uint32_t type) { return constant(type, uint32_t(Op::OpConstantNull), {}); }
uint32_t Builder::cComposite(uint32_t type, const std::vector<uint32_t>& parts) {
  return constant(type, uint32_t(Op::OpConstantComposite), parts);
}

uint32_t Builder::variable(uint32_t ptrType, uint32_t storageClass) {
  const uint32_t id = newId();
  addGlobal({uint32_t(Op::OpVariable), {ptrType, id, storageClass}});
  return id;
}

void Builder::decorate(uint32_t target, uint32_t decoration, const std::vector<uint32_t>& literals) {
  std::vector<uint32_t> ops = {target, decoration};
  ops.insert(ops.end(), literals.begin(), literals.end());
  m_.annotations.push_back({uint32_t(Op::OpDecorate), ops});
}

void Builder::memberDecorate(uint32_t type, uint32_t member, uint32_t decoration,
                             const std::vector<uint32_t>& literals) {
  std::vector<uint32_t> ops = {type, member, decoration};
  ops.insert(ops.end(), literals.begin(), literals.end());
  m_.annotations.push_back({uint32_t(Op::OpMemberDecorate), ops});
}

void Builder::name(uint32_t id, const std::string& n) {
  std::vector<uint32_t> ops = {id};
  for (uint32_t w : encodeString(n)) ops.push_back(w);
  m_.debug.push_back({uint32_t(Op::OpName), ops});
}

uint32_t Builder::importGlsl450() {
  if (glsl450_) return glsl450_;
  glsl450_ = newId();
  std::vector<uint32_t> ops = {glsl450_};
  for (uint32_t w : encodeString("GLSL.std.450")) ops.push_back(w);
  m_.imports.push_back({uint32_t(Op::OpExtInstImport), ops});
  return glsl450_;
}

bool Builder::isConstant(uint32_t id, uint32_t* value) const {
  const Instruction* d = def(id);
  if (!d || d->opcode != uint32_t(Op::OpConstant) || d->ops.size() != 3) return false;
  const Instruction* t = def(d->ops[0]);
  if (!t || t->opcode != uint32_t(Op::OpTypeInt) || t->ops[1] != 32) return false;
  if (value) *value = d->ops[2];
  return true;
}

uint32_t Builder::pointee(uint32_t ptrType) const {
  const Instruction* d = def(ptrType);
  if (!d || d->opcode != uint32_t(Op::OpTypePointer)) throw std::runtime_error("not a pointer type");
  return d->ops[2];
}

uint32_t Builder::storageClassOf(uint32_t ptrType) const {
  const Instruction* d = def(ptrType);
  if (!d || d->opcode != uint32_t(Op::OpTypePointer)) throw std::runtime_error("not a pointer type");
  return d->ops[1];
}

uint32_t Builder::decorationValue(uint32_t target, uint32_t decoration, bool* found) const {
  for (const Instruction& a : m_.annotations)
    if (a.opcode == uint32_t(Op::OpDecorate) && a.ops[0] == target && a.ops[1] == decoration) {
      if (found) *found = true;
      return a.ops.size() > 2 ? a.ops[2] : 0;
    }
  if (found) *found = false;
  return 0;
}

bool Builder::hasDecoration(uint32_t target, uint32_t decoration) const {
  bool found;
  decorationValue(target, decoration, &found);
  return found;
}

// ---- Emitter ----

uint32_t Emitter::op(uint32_t opcode, uint32_t type, const std::vector<uint32_t>& operands) {
  const uint32_t id = b_.newId();
  std::vector<uint32_t> ops = {type, id};
  ops.insert(ops.end(), operands.begin(), operands.end());
  out_->push_back({opcode, ops});
  b_.noteResult(out_->back());
  return id;
}

void Emitter::op0(uint32_t opcode, const std::vector<uint32_t>& operands) { out_->push_back({opcode, operands}); }

uint32_t Emitter::load(uint32_t type, uint32_t ptr, std::vector<uint32_t> mem) {
  std::vector<uint32_t> ops = {ptr};
  ops.insert(ops.end(), mem.begin(), mem.end());
  return op(uint32_t(Op::OpLoad), type, ops);
}

void Emitter::store(uint32_t ptr, uint32_t value, std::vector<uint32_t> mem) {
  std::vector<uint32_t> ops = {ptr, value};
  ops.insert(ops.end(), mem.begin(), mem.end());
  op0(uint32_t(Op::OpStore), ops);
}

uint32_t Emitter::chain(uint32_t ptrType, uint32_t base, const std::vector<uint32_t>& indices) {
  std::vector<uint32_t> ops = {base};
  ops.insert(ops.end(), indices.begin(), indices.end());
  return op(uint32_t(Op::OpAccessChain), ptrType, ops);
}

uint32_t Emitter::extract(uint32_t type, uint32_t composite, const std::vector<uint32_t>& indices) {
  std::vector<uint32_t> ops = {composite};
  ops.insert(ops.end(), indices.begin(), indices.end());
  return op(uint32_t(Op::OpCompositeExtract), type, ops);
}

uint32_t Emitter::construct(uint32_t type, const std::vector<uint32_t>& parts) {
  return op(uint32_t(Op::OpCompositeConstruct), type, parts);
}

uint32_t Emitter::bitcast(uint32_t type, uint32_t v) {
  if (b_.typeOf(v) == type) return v;
  return op(uint32_t(Op::OpBitcast), type, {v});
}

uint32_t Emitter::iadd(uint32_t a, uint32_t c) { return op(uint32_t(Op::OpIAdd), b_.tU32(), {a, c}); }
uint32_t Emitter::imul(uint32_t a, uint32_t c) { return op(uint32_t(Op::OpIMul), b_.tU32(), {a, c}); }
uint32_t Emitter::band(uint32_t a, uint32_t c) { return op(uint32_t(Op::OpBitwiseAnd), b_.tU32(), {a, c}); }
uint32_t Emitter::ieq(uint32_t a, uint32_t c) { return op(uint32_t(Op::OpIEqual), b_.tBool(), {a, c}); }
uint32_t Emitter::ult(uint32_t a, uint32_t c) { return op(uint32_t(Op::OpULessThan), b_.tBool(), {a, c}); }
uint32_t Emitter::select(uint32_t type, uint32_t cond, uint32_t a, uint32_t c) {
  return op(uint32_t(Op::OpSelect), type, {cond, a, c});
}
uint32_t Emitter::call(uint32_t ret, uint32_t fn, const std::vector<uint32_t>& args) {
  std::vector<uint32_t> ops = {fn};
  ops.insert(ops.end(), args.begin(), args.end());
  return op(uint32_t(Op::OpFunctionCall), ret, ops);
}
uint32_t Emitter::glsl(uint32_t type, uint32_t instruction, const std::vector<uint32_t>& args) {
  std::vector<uint32_t> ops = {b_.importGlsl450(), instruction};
  ops.insert(ops.end(), args.begin(), args.end());
  return op(uint32_t(Op::OpExtInst), type, ops);
}

// ---- FunctionBuilder ----

namespace {
std::vector<Instruction> gScratch;
}

FunctionBuilder::FunctionBuilder(Builder& b, uint32_t ret, const std::vector<uint32_t>& params, const std::string& name)
    : b_(b), e_(b, gScratch) {
  id_ = b_.newId();
  fn_.def = {uint32_t(Op::OpFunction), {ret, id_, 0, b_.tFn(ret, params)}};
  b_.noteResult(fn_.def);
  for (uint32_t p : params) {
    const uint32_t pid = b_.newId();
    fn_.params.push_back({uint32_t(Op::OpFunctionParameter), {p, pid}});
    b_.noteResult(fn_.params.back());
    params_.push_back(pid);
  }
  fn_.end = {uint32_t(Op::OpFunctionEnd), {}};
  b_.name(id_, name);
  begin(newLabel());
}

void FunctionBuilder::begin(uint32_t label) {
  if (!fn_.blocks.empty() && !terminated()) throw std::logic_error("FunctionBuilder: block not terminated");
  fn_.blocks.push_back({{uint32_t(Op::OpLabel), {label}}, {}});
  cur_ = fn_.blocks.size() - 1;
  // Blocks live in a vector that grows: bodies are rebuilt from a stable scratch list per block.
  e_.retarget(fn_.blocks[cur_].body);
}

uint32_t FunctionBuilder::localVar(uint32_t type) {
  const uint32_t ptr = b_.tPtr(uint32_t(spv::StorageClass::Function), type);
  const uint32_t id = b_.newId();
  locals_.push_back({uint32_t(Op::OpVariable), {ptr, id, uint32_t(spv::StorageClass::Function)}});
  b_.noteResult(locals_.back());
  return id;
}

bool FunctionBuilder::terminated() const {
  const auto& body = fn_.blocks[cur_].body;
  if (body.empty()) return false;
  switch (Op(body.back().opcode)) {
    case Op::OpBranch:
    case Op::OpBranchConditional:
    case Op::OpReturn:
    case Op::OpReturnValue:
    case Op::OpUnreachable:
    case Op::OpSwitch: return true;
    default: return false;
  }
}

void FunctionBuilder::ifThen(uint32_t cond, const std::function<void()>& then, const std::function<void()>& otherwise) {
  const uint32_t thenL = newLabel(), merge = newLabel(), elseL = otherwise ? newLabel() : merge;
  e_.op0(uint32_t(Op::OpSelectionMerge), {merge, 0});
  e_.op0(uint32_t(Op::OpBranchConditional), {cond, thenL, elseL});
  begin(thenL);
  then();
  if (!terminated()) e_.op0(uint32_t(Op::OpBranch), {merge});
  if (otherwise) {
    begin(elseL);
    otherwise();
    if (!terminated()) e_.op0(uint32_t(Op::OpBranch), {merge});
  }
  begin(merge);
}

void FunctionBuilder::loop(const std::function<uint32_t()>& cond, const std::function<void()>& body) {
  const uint32_t header = newLabel(), check = newLabel(), bodyL = newLabel(), cont = newLabel(), merge = newLabel();
  e_.op0(uint32_t(Op::OpBranch), {header});
  begin(header);
  e_.op0(uint32_t(Op::OpLoopMerge), {merge, cont, 0});
  e_.op0(uint32_t(Op::OpBranch), {check});
  begin(check);
  const uint32_t c = cond();
  e_.op0(uint32_t(Op::OpBranchConditional), {c, bodyL, merge});
  begin(bodyL);
  body();
  if (!terminated()) e_.op0(uint32_t(Op::OpBranch), {cont});
  begin(cont);
  e_.op0(uint32_t(Op::OpBranch), {header});
  begin(merge);
}

void FunctionBuilder::ret(uint32_t value) {
  if (value)
    e_.op0(uint32_t(Op::OpReturnValue), {value});
  else
    e_.op0(uint32_t(Op::OpReturn), {});
}

void FunctionBuilder::finish() {
  if (!terminated()) throw std::logic_error("FunctionBuilder: last block not terminated");
  auto& entry = fn_.blocks[0].body;
  entry.insert(entry.begin(), locals_.begin(), locals_.end());
  b_.module().functions.push_back(std::move(fn_));
}

}  // namespace serlayer::spirv

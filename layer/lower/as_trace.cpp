// Tracing the acceleration-structure operand of a trace / record hit back to its descriptor binding (an OpLoad
// of a DescriptorSet/Binding variable, or of an OpAccessChain into an array of them) or to
// OpConvertUToAccelerationStructureKHR (DESIGN.md); anything else fails.
#include <spirv/unified1/spirv.hpp11>

#include "layer/lower/context.h"

namespace serlayer::lower {

using spv::Op;

namespace {

const Instruction* findLocal(const Module& m, uint32_t id) {
  for (const auto& f : m.functions) {
    for (const Instruction& p : f.params)
      if (p.resultId() == id) return &p;
    for (const auto& blk : f.blocks)
      for (const Instruction& i : blk.body)
        if (i.resultId() == id) return &i;
  }
  return nullptr;
}

bool isAsOperandOp(uint32_t op) {
  switch (Op(op)) {
    case Op::OpHitObjectTraceRayEXT:
    case Op::OpHitObjectTraceReorderExecuteEXT:
    case Op::OpHitObjectTraceRayNV:
    case Op::OpHitObjectRecordHitNV:
    case Op::OpHitObjectRecordHitWithIndexNV: return true;
    default: return false;
  }
}

}  // namespace

AsSource traceAs(const Module& m, const Builder& b, uint32_t asId, const std::string& opName) {
  const Instruction* d = findLocal(m, asId);
  if (!d) d = b.def(asId);
  if (!d) fail(opName, "acceleration structure %" + std::to_string(asId) + " has no definition");
  switch (Op(d->opcode)) {
    case Op::OpCopyObject: return traceAs(m, b, d->ops[2], opName);
    case Op::OpConvertUToAccelerationStructureKHR: {
      AsSource s;
      s.address = true;
      s.addressId = d->ops[2];
      return s;
    }
    case Op::OpLoad: {
      uint32_t ptr = d->ops[2], index = 0;
      const Instruction* p = findLocal(m, ptr);
      if (p && (p->opcode == uint32_t(Op::OpAccessChain) || p->opcode == uint32_t(Op::OpInBoundsAccessChain))) {
        if (p->ops.size() != 4) fail(opName, "acceleration structure access chain with more than one index");
        ptr = p->ops[2];
        index = p->ops[3];
      } else if (p) {
        fail(opName, "acceleration structure loaded through " + p->name() + ", not a descriptor variable");
      }
      const Instruction* var = b.def(ptr);
      if (!var || var->opcode != uint32_t(Op::OpVariable))
        fail(opName, "acceleration structure is not loaded from a descriptor variable");
      AsSource s;
      bool hasSet = false, hasBinding = false;
      s.set = b.decorationValue(ptr, uint32_t(spv::Decoration::DescriptorSet), &hasSet);
      s.binding = b.decorationValue(ptr, uint32_t(spv::Decoration::Binding), &hasBinding);
      if (!hasSet || !hasBinding) fail(opName, "acceleration structure variable has no DescriptorSet/Binding");
      const Instruction* t = b.def(b.pointee(var->ops[0]));
      if (t && t->opcode == uint32_t(Op::OpTypeArray)) {
        if (!b.isConstant(t->ops[2], &s.count)) fail(opName, "descriptor array length is not a constant");
        if (!index) fail(opName, "acceleration structure array loaded whole");
        s.indexId = index;
      } else if (t && t->opcode == uint32_t(Op::OpTypeRuntimeArray)) {
        fail(opName, "acceleration structure from a runtime-sized descriptor array (no entry count)");
      }
      return s;
    }
    case Op::OpFunctionParameter:
      fail(opName, "acceleration structure is a function parameter (not traced across calls)");
    default: fail(opName, "acceleration structure comes from " + d->name());
  }
}

std::vector<AsSource> asSourcesOf(const Module& m, const Builder& b) {
  std::vector<AsSource> out;
  for (const auto& f : m.functions)
    for (const auto& blk : f.blocks)
      for (const Instruction& i : blk.body)
        if (isAsOperandOp(i.opcode)) out.push_back(traceAs(m, b, i.ops[1], i.name()));
  return out;
}

uint32_t Ctx::asEntry(Emitter& e, uint32_t asId, const std::string& opName) {
  const AsSource s = traceAs(m, b, asId, opName);
  if (s.address) {
    uint32_t addr = s.addressId;
    if (b.typeOf(addr) != uvec2()) addr = e.bitcast(uvec2(), addr);  // uint64 -> uvec2
    return e.call(u32(), fnFindAs(), {addr});
  }
  const AsBinding* binding = plan.find(s.set, s.binding);
  if (!binding) fail(opName, "acceleration structure binding missing from the pipeline plan");
  if (!s.indexId) return cu(binding->firstEntry);
  uint32_t index = 0;
  if (b.isConstant(s.indexId, &index)) return cu(binding->firstEntry + index);
  return e.iadd(cu(binding->firstEntry), e.bitcast(u32(), s.indexId));
}

}  // namespace serlayer::lower

// Access to the push constant, the DispatchInfo and the side buffer (DESIGN.md "What the shaders read"):
// arrays of uint words through PhysicalStorageBuffer pointers made by OpBitcast from a uvec2, so no Int64
// capability is needed (SPIR-V 1.5 OpBitcast: "an integer vector of two 32-bit components").
#include <spirv/unified1/spirv.hpp11>

#include "layer/lower/context.h"

namespace serlayer::lower {

using spv::Op;
using SC = spv::StorageClass;

uint32_t Ctx::wordsPtrType() {
  if (!wordsPtr_) {
    const uint32_t arr = b.tRuntimeArrayFresh(u32());
    b.decorate(arr, uint32_t(spv::Decoration::ArrayStride), {4});
    const uint32_t block = b.tStructFresh({arr});
    b.decorate(block, uint32_t(spv::Decoration::Block));
    b.memberDecorate(block, 0, uint32_t(spv::Decoration::Offset), {0});
    b.name(block, "SerWords");
    wordsPtr_ = b.tPtr(uint32_t(SC::PhysicalStorageBuffer), block);
  }
  return wordsPtr_;
}

void Ctx::pushConstant() {
  if (pcVar_) return;
  for (const Instruction& g : m.globals)
    if (g.opcode == uint32_t(Op::OpVariable) && g.ops[2] == uint32_t(SC::PushConstant)) pcVar_ = g.ops[1];
  if (pcVar_) {
    // Append the member to the application's block; its ranges must end at or before pushOffset (the runtime
    // checks the byte ranges of the layout; here only the declared offsets).
    const uint32_t type = b.pointee(b.typeOf(pcVar_));
    for (const Instruction& a : m.annotations)
      if (a.opcode == uint32_t(Op::OpMemberDecorate) && a.ops[0] == type &&
          a.ops[2] == uint32_t(spv::Decoration::Offset) && a.ops[3] >= opt.pushOffset)
        fail("OpVariable", "the application's push constants use byte " + std::to_string(a.ops[3]) +
                               ", at or after the layer's offset " + std::to_string(opt.pushOffset));
    const uint32_t member_type = uvec2();
    for (Instruction& g : m.globals)
      if (g.resultId() == type) {
        pcMember_ = uint32_t(g.ops.size() - 1);
        g.ops.push_back(member_type);
      }
    b.memberDecorate(type, pcMember_, uint32_t(spv::Decoration::Offset), {opt.pushOffset});
    return;
  }
  const uint32_t block = b.tStructFresh({uvec2()});
  b.decorate(block, uint32_t(spv::Decoration::Block));
  b.memberDecorate(block, 0, uint32_t(spv::Decoration::Offset), {opt.pushOffset});
  b.name(block, "SerPushConstants");
  pcVar_ = b.variable(b.tPtr(uint32_t(SC::PushConstant), block), uint32_t(SC::PushConstant));
  b.name(pcVar_, "serPush");
  newGlobals.push_back(pcVar_);
  pcMember_ = 0;
}

uint32_t Ctx::dispatchInfo(Emitter& e) {
  pushConstant();
  const uint32_t p = e.chain(b.tPtr(uint32_t(SC::PushConstant), uvec2()), pcVar_, {cu(pcMember_)});
  return e.bitcast(wordsPtrType(), e.load(uvec2(), p));
}

uint32_t Ctx::pointerAt(Emitter& e, uint32_t lowWord, uint32_t highWord) {
  return e.bitcast(wordsPtrType(), e.construct(uvec2(), {lowWord, highWord}));
}

namespace {
std::vector<uint32_t> memoryOperands(bool isVolatile) {
  // PhysicalStorageBuffer accesses need Aligned (SPIR-V 2.16.2 / VUID-StandaloneSpirv-PhysicalStorageBuffer64).
  const uint32_t mask = uint32_t(spv::MemoryAccessMask::Aligned) |
                        (isVolatile ? uint32_t(spv::MemoryAccessMask::Volatile) : 0u);
  return {mask, 4};
}
}  // namespace

uint32_t Ctx::loadWord(Emitter& e, uint32_t ptr, uint32_t index, bool isVolatile) {
  const uint32_t p = e.chain(b.tPtr(uint32_t(SC::PhysicalStorageBuffer), u32()), ptr, {cu(0), index});
  return e.load(u32(), p, memoryOperands(isVolatile));
}

void Ctx::storeWord(Emitter& e, uint32_t ptr, uint32_t index, uint32_t value, bool isVolatile) {
  const uint32_t p = e.chain(b.tPtr(uint32_t(SC::PhysicalStorageBuffer), u32()), ptr, {cu(0), index});
  e.store(p, e.bitcast(u32(), value), memoryOperands(isVolatile));
}

uint32_t Ctx::builtinVariable(uint32_t builtIn, uint32_t type) {
  for (const Instruction& g : m.globals)
    if (g.opcode == uint32_t(Op::OpVariable) && g.ops[2] == uint32_t(SC::Input)) {
      bool found = false;
      if (b.decorationValue(g.ops[1], uint32_t(spv::Decoration::BuiltIn), &found) == builtIn && found)
        return g.ops[1];
    }
  const uint32_t v = b.variable(b.tPtr(uint32_t(SC::Input), type), uint32_t(SC::Input));
  b.decorate(v, uint32_t(spv::Decoration::BuiltIn), {builtIn});
  newGlobals.push_back(v);
  return v;
}

uint32_t Ctx::launchIndex(Emitter& e) {
  const uint32_t uvec3 = b.tVec(u32(), 3);
  auto load = [&](spv::BuiltIn bi) {
    const uint32_t var = builtinVariable(uint32_t(bi), uvec3);
    return e.bitcast(uvec3, e.load(b.pointee(b.typeOf(var)), var));
  };
  const uint32_t id = load(spv::BuiltIn::LaunchIdKHR), size = load(spv::BuiltIn::LaunchSizeKHR);
  auto comp = [&](uint32_t v, uint32_t i) { return e.extract(u32(), v, {i}); };
  // x + w * (y + h * z) (DESIGN.md).
  const uint32_t yz = e.iadd(comp(id, 1), e.imul(comp(size, 1), comp(id, 2)));
  return e.iadd(comp(id, 0), e.imul(comp(size, 0), yz));
}

SlotAccess Ctx::slot(Emitter& e) {
  SlotAccess s;
  s.info = dispatchInfo(e);
  s.side = pointerAt(e, infoWord(e, s.info, 0), infoWord(e, s.info, 1));
  s.slot = launchIndex(e);
  // Slots start at byte align(slotCount * 4, 16), i.e. word (slotCount + 3) & ~3.
  const uint32_t count = infoWord(e, s.info, 2);
  const uint32_t first = e.band(e.iadd(count, cu(3)), cu(~3u));
  s.base = e.iadd(first, e.imul(s.slot, cu(kSlotWords)));
  return s;
}

uint32_t Ctx::instanceWord(Emitter& e, uint32_t info, uint32_t entry, uint32_t instance, uint32_t word) {
  const uint32_t at = e.iadd(cu(kDispatchInfoEntryWord), e.imul(entry, cu(kDispatchInfoEntryWords)));
  const uint32_t copy = pointerAt(e, loadWord(e, info, e.iadd(at, cu(2)), false),
                                  loadWord(e, info, e.iadd(at, cu(3)), false));
  // VkAccelerationStructureInstanceKHR: 16 words.
  return loadWord(e, copy, e.iadd(e.imul(instance, cu(16)), cu(word)), false);
}

}  // namespace serlayer::lower

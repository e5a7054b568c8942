#include "layer/spirv/module.h"

#include <spirv/unified1/spirv.hpp11>

#include "layer/spirv/grammar.h"

namespace serlayer::spirv {

using spv::Op;

uint32_t Instruction::resultId() const {
  if (!hasResult(opcode)) return 0;
  const size_t at = hasResultType(opcode) ? 1 : 0;
  return at < ops.size() ? ops[at] : 0;
}

uint32_t Instruction::typeId() const { return hasResultType(opcode) && !ops.empty() ? ops[0] : 0; }

void Instruction::forEachId(const std::function<void(uint32_t&)>& f, bool withResult) {
  walkOperands(opcode, ops, [&](size_t w, Role r) {
    if (r == Role::Id || r == Role::ResultType || (withResult && r == Role::Result)) f(ops[w]);
  });
}

void Instruction::forEachId(const std::function<void(uint32_t)>& f, bool withResult) const {
  walkOperands(opcode, ops, [&](size_t w, Role r) {
    if (r == Role::Id || r == Role::ResultType || (withResult && r == Role::Result)) f(ops[w]);
  });
}

std::string Instruction::name() const { return opcodeName(opcode); }

std::vector<uint32_t> encodeString(std::string_view s) {
  std::vector<uint32_t> out(s.size() / 4 + 1, 0);
  for (size_t i = 0; i < s.size(); ++i) out[i / 4] |= uint32_t(uint8_t(s[i])) << (8 * (i % 4));
  return out;
}

std::string decodeString(std::span<const uint32_t> ops, size_t at) {
  std::string s;
  for (size_t w = at; w < ops.size(); ++w)
    for (int b = 0; b < 4; ++b) {
      const char c = char((ops[w] >> (8 * b)) & 0xFF);
      if (!c) return s;
      s += c;
    }
  return s;
}

namespace {

enum class Section { Capability, Extension, Import, MemoryModel, EntryPoint, ExecutionMode, Debug, Annotation, Global };

Section sectionOf(uint32_t opcode) {
  switch (Op(opcode)) {
    case Op::OpCapability: return Section::Capability;
    case Op::OpExtension: return Section::Extension;
    case Op::OpExtInstImport: return Section::Import;
    case Op::OpMemoryModel: return Section::MemoryModel;
    case Op::OpEntryPoint: return Section::EntryPoint;
    case Op::OpExecutionMode:
    case Op::OpExecutionModeId: return Section::ExecutionMode;
    case Op::OpString:
    case Op::OpSourceExtension:
    case Op::OpSource:
    case Op::OpSourceContinued:
    case Op::OpName:
    case Op::OpMemberName:
    case Op::OpModuleProcessed: return Section::Debug;
    case Op::OpDecorate:
    case Op::OpMemberDecorate:
    case Op::OpDecorationGroup:
    case Op::OpGroupDecorate:
    case Op::OpGroupMemberDecorate:
    case Op::OpDecorateId:
    case Op::OpDecorateString:
    case Op::OpMemberDecorateString: return Section::Annotation;
    default: return Section::Global;
  }
}

void put(std::vector<uint32_t>& out, const Instruction& i) {
  out.push_back(uint32_t(i.ops.size() + 1) << 16 | i.opcode);
  out.insert(out.end(), i.ops.begin(), i.ops.end());
}

bool isTerminator(uint32_t op) {
  switch (Op(op)) {
    case Op::OpBranch:
    case Op::OpBranchConditional:
    case Op::OpSwitch:
    case Op::OpReturn:
    case Op::OpReturnValue:
    case Op::OpKill:
    case Op::OpUnreachable:
    case Op::OpTerminateInvocation:
    case Op::OpIgnoreIntersectionKHR:
    case Op::OpTerminateRayKHR:
    case Op::OpEmitMeshTasksEXT: return true;
    default: return false;
  }
}

}  // namespace

Module Module::parse(std::span<const uint32_t> words) {
  if (words.size() < 5 || words[0] != spv::MagicNumber) throw ParseError("not a SPIR-V module (magic number)");
  Module m;
  m.version = words[1], m.generator = words[2], m.bound = words[3], m.schema = words[4];
  Function* fn = nullptr;
  Block* block = nullptr;
  for (size_t at = 5; at < words.size();) {
    const uint32_t count = words[at] >> 16, opcode = words[at] & 0xFFFF;
    if (count == 0 || at + count > words.size())
      throw ParseError("bad word count at word " + std::to_string(at));
    Instruction inst(opcode, std::vector<uint32_t>(words.begin() + at + 1, words.begin() + at + count));
    at += count;
    if (!fn) {
      if (opcode == uint32_t(Op::OpFunction)) {
        m.functions.push_back({std::move(inst), {}, {}, {}});
        fn = &m.functions.back();
        continue;
      }
      switch (sectionOf(opcode)) {
        case Section::Capability: m.capabilities.push_back(std::move(inst)); break;
        case Section::Extension: m.extensions.push_back(std::move(inst)); break;
        case Section::Import: m.imports.push_back(std::move(inst)); break;
        case Section::MemoryModel: m.memoryModel.push_back(std::move(inst)); break;
        case Section::EntryPoint: m.entryPoints.push_back(std::move(inst)); break;
        case Section::ExecutionMode: m.executionModes.push_back(std::move(inst)); break;
        case Section::Debug: m.debug.push_back(std::move(inst)); break;
        case Section::Annotation: m.annotations.push_back(std::move(inst)); break;
        case Section::Global: m.globals.push_back(std::move(inst)); break;
      }
      continue;
    }
    if (opcode == uint32_t(Op::OpFunctionEnd)) {
      if (block) throw ParseError("OpFunctionEnd inside a block");
      fn->end = std::move(inst);
      fn = nullptr;
    } else if (opcode == uint32_t(Op::OpFunctionParameter) && fn->blocks.empty()) {
      fn->params.push_back(std::move(inst));
    } else if (opcode == uint32_t(Op::OpLabel)) {
      if (block) throw ParseError("OpLabel inside a block");
      fn->blocks.push_back({std::move(inst), {}});
      block = &fn->blocks.back();
    } else {
      if (!block) throw ParseError(opcodeName(opcode) + " outside a block");
      const bool term = isTerminator(opcode);
      block->body.push_back(std::move(inst));
      if (term) block = nullptr;
    }
  }
  if (fn) throw ParseError("function without OpFunctionEnd");
  if (m.memoryModel.size() != 1) throw ParseError("module needs exactly one OpMemoryModel");
  return m;
}

std::vector<uint32_t> Module::emit() const {
  std::vector<uint32_t> out = {spv::MagicNumber, version, generator, bound, schema};
  for (const auto* section : {&capabilities, &extensions, &imports, &memoryModel, &entryPoints, &executionModes,
                              &debug, &annotations, &globals})
    for (const Instruction& i : *section) put(out, i);
  for (const Function& f : functions) {
    put(out, f.def);
    for (const Instruction& p : f.params) put(out, p);
    for (const Block& b : f.blocks) {
      put(out, b.label);
      for (const Instruction& i : b.body) put(out, i);
    }
    put(out, f.end);
  }
  return out;
}

void Module::forEach(const std::function<void(Instruction&)>& f) {
  for (auto* section : {&capabilities, &extensions, &imports, &memoryModel, &entryPoints, &executionModes, &debug,
                        &annotations, &globals})
    for (Instruction& i : *section) f(i);
  for (Function& fn : functions) {
    f(fn.def);
    for (Instruction& p : fn.params) f(p);
    for (Block& b : fn.blocks) {
      f(b.label);
      for (Instruction& i : b.body) f(i);
    }
    f(fn.end);
  }
}

void Module::forEach(const std::function<void(const Instruction&)>& f) const {
  const_cast<Module*>(this)->forEach([&](Instruction& i) { f(i); });
}

}  // namespace serlayer::spirv

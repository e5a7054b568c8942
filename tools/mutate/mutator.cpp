#include "tools/mutate/mutator.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <map>
#include <set>

#include <glslang/SPIRV/spirv.hpp11>
#include <spirv-tools/libspirv.h>

namespace ser::mutation {

namespace {

using spv::Op;

constexpr size_t kHeaderWords = 5;  // magic, version, generator, bound, schema
constexpr size_t kBoundWord = 3;

constexpr uint32_t op(Op o) { return static_cast<uint32_t>(o); }
constexpr uint32_t word0(uint32_t words, Op o) { return (words << 16) | op(o); }

struct Named {
  const char* name;
  uint32_t value;
};

template <typename E>
constexpr Named named(const char* name, E value) {
  return {name, static_cast<uint32_t>(value)};
}

// Values of one type that a driver could confuse: every ordered pair within a group is an operator.
void addGroup(std::vector<Operator>& ops, const std::string& family, Operator::Kind kind,
              std::initializer_list<Named> group) {
  for (const Named& a : group)
    for (const Named& b : group)
      if (a.value != b.value) ops.push_back({family, std::string(a.name) + "->" + b.name, kind, a.value, b.value});
}

// The execute instructions, plain and fused, with where their operands are (word index in the
// instruction; the opcode word is 0). None has a result.
struct ExecuteForm {
  const char* name;
  Op opcode;
  uint32_t payloadWord;
  uint32_t wordsWithoutHint;  // the fused reorders take an optional hint and bit count after these
  Op withoutExecute;          // skip: the instruction that does the rest (Max: none, plain execute)
};
constexpr ExecuteForm kExecuteForms[] = {
    {"ExecuteShaderNV", Op::OpHitObjectExecuteShaderNV, 2, 3, Op::Max},
    {"ExecuteShaderEXT", Op::OpHitObjectExecuteShaderEXT, 2, 3, Op::Max},
    // (h, payload[, hint, bits])
    {"ReorderExecuteShaderEXT", Op::OpHitObjectReorderExecuteShaderEXT, 2, 3, Op::OpReorderThreadWithHitObjectEXT},
    // (h, as, flags, cull, offset, stride, miss, origin, tmin, direction, tmax, payload[, hint, bits])
    {"TraceReorderExecuteEXT", Op::OpHitObjectTraceReorderExecuteEXT, 12, 13, Op::OpHitObjectTraceRayEXT},
    // (h, as, flags, cull, offset, stride, miss, origin, tmin, direction, tmax, time, payload[, hint, bits])
    {"TraceMotionReorderExecuteEXT", Op::OpHitObjectTraceMotionReorderExecuteEXT, 13, 14,
     Op::OpHitObjectTraceRayMotionEXT},
};

const ExecuteForm* executeForm(uint32_t opcode) {
  for (const ExecuteForm& f : kExecuteForms)
    if (op(f.opcode) == opcode) return &f;
  return nullptr;
}

// The hinted reorders: the words before the optional (hint, bits) pair. OpReorderThreadWithHint always
// has it (hint, bits).
struct HintForm {
  Op opcode;
  uint32_t wordsWithoutHint;
};
constexpr HintForm kHintForms[] = {
    {Op::OpReorderThreadWithHintNV, 1},
    {Op::OpReorderThreadWithHintEXT, 1},
    {Op::OpReorderThreadWithHitObjectNV, 2},
    {Op::OpReorderThreadWithHitObjectEXT, 2},
    {Op::OpHitObjectReorderExecuteShaderEXT, 3},
    {Op::OpHitObjectTraceReorderExecuteEXT, 13},
    {Op::OpHitObjectTraceMotionReorderExecuteEXT, 14},
};

// The float built-ins and getters float.ulp perturbs.
constexpr spv::BuiltIn kFloatBuiltIns[] = {
    spv::BuiltIn::RayTminKHR,           spv::BuiltIn::RayTmaxKHR,           spv::BuiltIn::HitTNV,
    spv::BuiltIn::WorldRayOriginKHR,    spv::BuiltIn::WorldRayDirectionKHR, spv::BuiltIn::ObjectRayOriginKHR,
    spv::BuiltIn::ObjectRayDirectionKHR, spv::BuiltIn::ObjectToWorldKHR,    spv::BuiltIn::WorldToObjectKHR,
};
constexpr Op kFloatGetters[] = {
    Op::OpHitObjectGetRayTMinEXT,           Op::OpHitObjectGetRayTMaxEXT,
    Op::OpHitObjectGetWorldRayOriginEXT,    Op::OpHitObjectGetWorldRayDirectionEXT,
    Op::OpHitObjectGetObjectRayOriginEXT,   Op::OpHitObjectGetObjectRayDirectionEXT,
    Op::OpHitObjectGetObjectToWorldEXT,     Op::OpHitObjectGetWorldToObjectEXT,
    Op::OpHitObjectGetRayTMinNV,            Op::OpHitObjectGetRayTMaxNV,
    Op::OpHitObjectGetWorldRayOriginNV,     Op::OpHitObjectGetWorldRayDirectionNV,
    Op::OpHitObjectGetObjectRayOriginNV,    Op::OpHitObjectGetObjectRayDirectionNV,
    Op::OpHitObjectGetObjectToWorldNV,      Op::OpHitObjectGetWorldToObjectNV,
};

const char* const kHintBitsEquivalence =
    "a reorder's coherence hint never changes what an invocation computes, only how invocations may be "
    "regrouped (and under hint NONE they are not)";

std::vector<Operator> makeOperators() {
  using spv::BuiltIn;
  std::vector<Operator> ops;
  const auto B = Operator::Kind::BuiltIn;
  // The four indices of a hit are 32-bit integers (GLSL int); the others are of one type within a group.
  addGroup(ops, "builtin.index", B,
           {named("InstanceId", BuiltIn::InstanceId), named("InstanceCustomIndex", BuiltIn::InstanceCustomIndexKHR),
            named("GeometryIndex", BuiltIn::RayGeometryIndexKHR), named("PrimitiveId", BuiltIn::PrimitiveId)});
  addGroup(ops, "builtin.t_range", B, {named("RayTmin", BuiltIn::RayTminKHR), named("RayTmax", BuiltIn::RayTmaxKHR)});
  addGroup(ops, "builtin.origin", B,
           {named("WorldRayOrigin", BuiltIn::WorldRayOriginKHR), named("ObjectRayOrigin", BuiltIn::ObjectRayOriginKHR)});
  addGroup(ops, "builtin.direction", B,
           {named("WorldRayDirection", BuiltIn::WorldRayDirectionKHR),
            named("ObjectRayDirection", BuiltIn::ObjectRayDirectionKHR)});
  addGroup(ops, "builtin.matrix", B,
           {named("ObjectToWorld", BuiltIn::ObjectToWorldKHR), named("WorldToObject", BuiltIn::WorldToObjectKHR)});

  const auto O = Operator::Kind::Opcode;
  addGroup(ops, "getter.index", O,
           {named("GetInstanceIdEXT", Op::OpHitObjectGetInstanceIdEXT),
            named("GetInstanceCustomIndexEXT", Op::OpHitObjectGetInstanceCustomIndexEXT),
            named("GetGeometryIndexEXT", Op::OpHitObjectGetGeometryIndexEXT),
            named("GetPrimitiveIndexEXT", Op::OpHitObjectGetPrimitiveIndexEXT)});
  addGroup(ops, "getter.index", O,
           {named("GetInstanceIdNV", Op::OpHitObjectGetInstanceIdNV),
            named("GetInstanceCustomIndexNV", Op::OpHitObjectGetInstanceCustomIndexNV),
            named("GetGeometryIndexNV", Op::OpHitObjectGetGeometryIndexNV),
            named("GetPrimitiveIndexNV", Op::OpHitObjectGetPrimitiveIndexNV)});
  addGroup(ops, "getter.t_range", O,
           {named("GetRayTMinEXT", Op::OpHitObjectGetRayTMinEXT), named("GetRayTMaxEXT", Op::OpHitObjectGetRayTMaxEXT)});
  addGroup(ops, "getter.t_range", O,
           {named("GetRayTMinNV", Op::OpHitObjectGetRayTMinNV), named("GetRayTMaxNV", Op::OpHitObjectGetRayTMaxNV)});
  addGroup(ops, "getter.origin", O,
           {named("GetWorldRayOriginEXT", Op::OpHitObjectGetWorldRayOriginEXT),
            named("GetObjectRayOriginEXT", Op::OpHitObjectGetObjectRayOriginEXT)});
  addGroup(ops, "getter.origin", O,
           {named("GetWorldRayOriginNV", Op::OpHitObjectGetWorldRayOriginNV),
            named("GetObjectRayOriginNV", Op::OpHitObjectGetObjectRayOriginNV)});
  addGroup(ops, "getter.direction", O,
           {named("GetWorldRayDirectionEXT", Op::OpHitObjectGetWorldRayDirectionEXT),
            named("GetObjectRayDirectionEXT", Op::OpHitObjectGetObjectRayDirectionEXT)});
  addGroup(ops, "getter.direction", O,
           {named("GetWorldRayDirectionNV", Op::OpHitObjectGetWorldRayDirectionNV),
            named("GetObjectRayDirectionNV", Op::OpHitObjectGetObjectRayDirectionNV)});
  addGroup(ops, "getter.matrix", O,
           {named("GetObjectToWorldEXT", Op::OpHitObjectGetObjectToWorldEXT),
            named("GetWorldToObjectEXT", Op::OpHitObjectGetWorldToObjectEXT)});
  addGroup(ops, "getter.matrix", O,
           {named("GetObjectToWorldNV", Op::OpHitObjectGetObjectToWorldNV),
            named("GetWorldToObjectNV", Op::OpHitObjectGetWorldToObjectNV)});
  addGroup(ops, "getter.hit_miss", O,
           {named("IsHitEXT", Op::OpHitObjectIsHitEXT), named("IsMissEXT", Op::OpHitObjectIsMissEXT)});
  addGroup(ops, "getter.hit_miss", O,
           {named("IsHitNV", Op::OpHitObjectIsHitNV), named("IsMissNV", Op::OpHitObjectIsMissNV)});

  ops.push_back({"drop.set_sbt_index", "SetShaderBindingTableRecordIndexEXT", Operator::Kind::Drop,
                 op(Op::OpHitObjectSetShaderBindingTableRecordIndexEXT)});
  for (const auto& [family, kind] : {std::pair{"execute.skip", Operator::Kind::ExecuteSkip},
                                     std::pair{"execute.repeat", Operator::Kind::ExecuteRepeat},
                                     std::pair{"execute.other_payload", Operator::Kind::ExecuteOtherPayload}})
    for (const ExecuteForm& f : kExecuteForms) ops.push_back({family, f.name, kind, op(f.opcode)});
  for (int32_t delta : {+1, -1}) {
    Operator o{"hint.bits", delta > 0 ? "+1" : "-1", Operator::Kind::HintBits};
    o.delta = delta;
    o.equivalentBySpec = kHintBitsEquivalence;
    ops.push_back(o);
  }
  for (const auto& [name, factor] : {std::pair{"4ulp", 1.0f + 4 * 0x1p-23f}, std::pair{"rel1e-3", 1.001f}}) {
    Operator o{"float.ulp", name, Operator::Kind::FloatScale};
    o.factor = factor;
    ops.push_back(o);
  }
  return ops;
}

struct Instruction {
  size_t offset;  // of its first word
  uint32_t opcode;
  uint32_t words;
};

// The module's instructions in order; empty if the words are not a well-formed module.
std::vector<Instruction> instructions(const std::vector<uint32_t>& spirv) {
  std::vector<Instruction> out;
  if (spirv.size() < kHeaderWords || spirv[0] != spv::MagicNumber) return out;
  for (size_t i = kHeaderWords; i < spirv.size();) {
    const uint32_t words = spirv[i] >> 16;
    if (words == 0 || i + words > spirv.size()) return {};
    out.push_back({i, spirv[i] & 0xFFFFu, words});
    i += words;
  }
  return out;
}

// The id of the variable decorated BuiltIn `builtin`, or 0.
uint32_t builtinVariable(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code, uint32_t builtin,
                         size_t* decorationWord = nullptr) {
  for (const Instruction& in : code)
    if (in.opcode == op(Op::OpDecorate) && in.words >= 4 &&
        spirv[in.offset + 2] == static_cast<uint32_t>(spv::Decoration::BuiltIn) && spirv[in.offset + 3] == builtin) {
      if (decorationWord) *decorationWord = in.offset + 3;
      return spirv[in.offset + 1];
    }
  return 0;
}

// The words that name `variable` as the pointer of a load or the base of an access chain.
std::vector<size_t> pointerUses(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code,
                                uint32_t variable) {
  std::vector<size_t> uses;
  for (const Instruction& in : code) {
    const auto o = static_cast<Op>(in.opcode);
    const bool pointerAt3 = o == Op::OpLoad || o == Op::OpAccessChain || o == Op::OpInBoundsAccessChain ||
                            o == Op::OpPtrAccessChain;
    if (pointerAt3 && in.words >= 4 && spirv[in.offset + 3] == variable) uses.push_back(in.offset + 3);
  }
  return uses;
}

// One change of a mutant: `remove` words at `at` replaced by `insert`.
struct Edit {
  size_t at;
  size_t remove;
  std::vector<uint32_t> insert;
};
// A site: its edits (disjoint, at distinct positions) and how many new ids it takes (the bound grows).
struct Site {
  std::vector<Edit> edits;
  uint32_t newIds = 0;
  std::string what;  // float.ulp: the getter or built-in perturbed (SiteInfo)
};

Site replaceWord(size_t at, uint32_t value) { return {{{at, 1, {value}}}}; }

// Where the first OpFunction starts (new constants go right before it), or 0 if the module has none.
size_t firstFunction(const std::vector<Instruction>& code) {
  for (const Instruction& in : code)
    if (in.opcode == op(Op::OpFunction)) return in.offset;
  return 0;
}

std::vector<Site> builtinSites(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code,
                               const Operator& o) {
  std::vector<Site> out;
  size_t decoration = 0;
  const uint32_t from = builtinVariable(spirv, code, o.from, &decoration);
  if (!from) return out;
  if (const uint32_t to = builtinVariable(spirv, code, o.to)) {
    // Both built-ins are read: each read of `from` reads `to` instead.
    for (size_t word : pointerUses(spirv, code, from)) out.push_back(replaceWord(word, to));
  } else {
    // Only `from` is declared: it becomes `to`.
    out.push_back(replaceWord(decoration, o.to));
  }
  return out;
}

std::vector<Site> executeSites(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code,
                               const Operator& o) {
  std::vector<Site> out;
  const ExecuteForm* form = executeForm(o.from);
  if (!form) return out;
  std::vector<uint32_t> payloads;  // the RayPayloadKHR variables, for other_payload
  for (const Instruction& in : code)
    if (in.opcode == op(Op::OpVariable) && in.words >= 4 &&
        spirv[in.offset + 3] == static_cast<uint32_t>(spv::StorageClass::RayPayloadKHR))
      payloads.push_back(spirv[in.offset + 2]);
  for (const Instruction& in : code) {
    if (in.opcode != o.from) continue;
    const bool hinted = form->withoutExecute != Op::Max && in.words == form->wordsWithoutHint + 2;
    if (in.words != form->wordsWithoutHint && !hinted) continue;  // not a form this operator knows
    const uint32_t hitObject = spirv[in.offset + 1], payload = spirv[in.offset + form->payloadWord];
    const std::vector<uint32_t> again = {word0(3, Op::OpHitObjectExecuteShaderEXT), hitObject, payload};
    switch (o.kind) {
      case Operator::Kind::ExecuteSkip: {
        std::vector<uint32_t> rest;  // what the fused form does but the execute
        if (form->withoutExecute == Op::OpHitObjectTraceRayEXT || form->withoutExecute == Op::OpHitObjectTraceRayMotionEXT) {
          // The trace operands are the fused form's, up to and including the payload.
          const uint32_t traceWords = form->payloadWord + 1;
          rest.push_back(word0(traceWords, form->withoutExecute));
          rest.insert(rest.end(), spirv.begin() + in.offset + 1, spirv.begin() + in.offset + traceWords);
        }
        if (form->withoutExecute != Op::Max) {
          rest.push_back(word0(hinted ? 4 : 2, Op::OpReorderThreadWithHitObjectEXT));
          rest.push_back(hitObject);
          if (hinted) rest.insert(rest.end(), spirv.begin() + in.offset + in.words - 2, spirv.begin() + in.offset + in.words);
        }
        out.push_back({{{in.offset, in.words, rest}}});
        break;
      }
      case Operator::Kind::ExecuteRepeat:
        if (form->withoutExecute == Op::Max)  // the plain execute again, right after itself
          out.push_back({{{in.offset + in.words, 0, {spirv.begin() + in.offset, spirv.begin() + in.offset + in.words}}}});
        else
          out.push_back({{{in.offset + in.words, 0, again}}});
        break;
      case Operator::Kind::ExecuteOtherPayload:
        for (uint32_t other : payloads)
          if (other != payload) out.push_back(replaceWord(in.offset + form->payloadWord, other));
        break;
      default: break;
    }
  }
  return out;
}

std::vector<Site> hintBitsSites(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code,
                                const Operator& o) {
  std::vector<Site> out;
  std::set<uint32_t> int32Types;
  std::map<uint32_t, std::pair<uint32_t, uint32_t>> constants;  // id -> (type, value) of 32-bit int constants
  for (const Instruction& in : code) {
    if (in.opcode == op(Op::OpTypeInt) && in.words == 4 && spirv[in.offset + 2] == 32) int32Types.insert(spirv[in.offset + 1]);
    if (in.opcode == op(Op::OpConstant) && in.words == 4 && int32Types.count(spirv[in.offset + 1]))
      constants[spirv[in.offset + 2]] = {spirv[in.offset + 1], spirv[in.offset + 3]};
  }
  const size_t constantsEnd = firstFunction(code);
  if (!constantsEnd) return out;
  for (const Instruction& in : code)
    for (const HintForm& f : kHintForms) {
      if (in.opcode != op(f.opcode) || in.words != f.wordsWithoutHint + 2) continue;
      const size_t bitsWord = in.offset + in.words - 1;
      const auto c = constants.find(spirv[bitsWord]);
      if (c == constants.end()) continue;  // a bit count computed at run time
      const auto [type, value] = c->second;
      const uint32_t bits = static_cast<uint32_t>(std::clamp<int64_t>(int64_t(value) + o.delta, 0, 32));
      if (bits == value) continue;
      const uint32_t id = spirv[kBoundWord];
      out.push_back({{{constantsEnd, 0, {word0(4, Op::OpConstant), type, id, bits}}, {bitsWord, 1, {id}}}, 1});
    }
  return out;
}

// An instruction as spvBinaryParse sees it: where it is, its ids, and where it names an id as an operand.
struct Parsed {
  size_t offset;
  uint32_t opcode, typeId, resultId;
  std::vector<size_t> idOperands;  // absolute word positions of its operands of type <id>
};

// Every instruction of the module with its operand kinds; empty if SPIRV-Tools cannot parse it.
std::vector<Parsed> parse(const std::vector<uint32_t>& spirv) {
  struct State {
    std::vector<Parsed> out;
    size_t offset = kHeaderWords;
  } state;
  spv_context context = spvContextCreate(SPV_ENV_UNIVERSAL_1_6);
  const spv_result_t result = spvBinaryParse(
      context, &state, spirv.data(), spirv.size(), nullptr,
      [](void* user, const spv_parsed_instruction_t* in) {
        State& s = *static_cast<State*>(user);
        Parsed p{s.offset, in->opcode, in->type_id, in->result_id, {}};
        for (uint16_t k = 0; k < in->num_operands; ++k)
          if (in->operands[k].type == SPV_OPERAND_TYPE_ID) p.idOperands.push_back(s.offset + in->operands[k].offset);
        s.offset += in->num_words;
        s.out.push_back(std::move(p));
        return SPV_SUCCESS;
      },
      nullptr);
  spvContextDestroy(context);
  if (result != SPV_SUCCESS) return {};
  return std::move(state.out);
}

// Names for site descriptions, from the operators' own: "GetRayTMinNV", "RayTmin" (the part before "->").
std::string operandName(Operator::Kind kind, uint32_t value) {
  for (const Operator& o : allOperators())
    if (o.kind == kind && o.from == value) return o.name.substr(0, o.name.find("->"));
  return "";
}
std::string opcodeName(uint32_t opcode) {
  const std::string n = operandName(Operator::Kind::Opcode, opcode);
  return n.empty() ? "opcode " + std::to_string(opcode) : n;
}
std::string builtInName(uint32_t builtin) {
  if (builtin == static_cast<uint32_t>(spv::BuiltIn::HitTNV)) return "HitT";
  const std::string n = operandName(Operator::Kind::BuiltIn, builtin);
  return n.empty() ? "BuiltIn " + std::to_string(builtin) : n;
}

std::vector<Site> floatSites(const std::vector<uint32_t>& spirv, const std::vector<Instruction>& code,
                             const Operator& o) {
  std::vector<Site> out;
  const size_t constantsEnd = firstFunction(code);
  if (!constantsEnd) return out;
  const std::vector<Parsed> parsed = parse(spirv);
  // Float types: id -> (the float32 scalar type, the multiply for a value of that type).
  std::map<uint32_t, std::pair<uint32_t, Op>> floatTypes;
  std::map<uint32_t, uint32_t> builtIns, pointers;  // float built-in variables (-> BuiltIn); they and chains into them
  for (const Instruction& in : code)
    if (in.opcode == op(Op::OpDecorate) && in.words == 4 &&
        spirv[in.offset + 2] == static_cast<uint32_t>(spv::Decoration::BuiltIn) &&
        std::find(std::begin(kFloatBuiltIns), std::end(kFloatBuiltIns), static_cast<spv::BuiltIn>(spirv[in.offset + 3])) !=
            std::end(kFloatBuiltIns))
      builtIns[spirv[in.offset + 1]] = spirv[in.offset + 3];
  // Uses of each id in the function bodies (annotations and debug names keep naming the original).
  std::map<uint32_t, std::vector<size_t>> uses;
  bool inFunction = false;
  for (const Parsed& p : parsed) {
    const size_t at = p.offset;
    if (p.opcode == op(Op::OpFunction)) inFunction = true;
    if (inFunction)
      for (size_t w : p.idOperands) uses[spirv[w]].push_back(w);
    if (p.opcode == op(Op::OpFunctionEnd)) inFunction = false;
    if (p.opcode == op(Op::OpTypeFloat) && spirv[at + 2] == 32) floatTypes[p.resultId] = {p.resultId, Op::OpFMul};
    if (p.opcode == op(Op::OpTypeVector)) {
      const auto c = floatTypes.find(spirv[at + 2]);
      if (c != floatTypes.end() && c->second.second == Op::OpFMul)
        floatTypes[p.resultId] = {c->second.first, Op::OpVectorTimesScalar};
    }
    if (p.opcode == op(Op::OpTypeMatrix)) {
      const auto c = floatTypes.find(spirv[at + 2]);
      if (c != floatTypes.end() && c->second.second == Op::OpVectorTimesScalar)
        floatTypes[p.resultId] = {c->second.first, Op::OpMatrixTimesScalar};
    }
    if (p.opcode == op(Op::OpVariable) && builtIns.count(p.resultId)) pointers[p.resultId] = builtIns[p.resultId];
    if ((p.opcode == op(Op::OpAccessChain) || p.opcode == op(Op::OpInBoundsAccessChain)) && pointers.count(spirv[at + 3]))
      pointers[p.resultId] = pointers[spirv[at + 3]];
  }
  for (const Parsed& p : parsed) {
    const bool getter = std::find(std::begin(kFloatGetters), std::end(kFloatGetters), static_cast<Op>(p.opcode)) !=
                        std::end(kFloatGetters);
    const bool builtInLoad = p.opcode == op(Op::OpLoad) && pointers.count(spirv[p.offset + 3]);
    if (!getter && !builtInLoad) continue;
    const auto type = floatTypes.find(p.typeId);
    if (type == floatTypes.end()) continue;
    const auto [scalar, multiply] = type->second;
    const uint32_t constant = spirv[kBoundWord], product = constant + 1;
    Site site{{{constantsEnd, 0, {word0(4, Op::OpConstant), scalar, constant, std::bit_cast<uint32_t>(o.factor)}},
               {p.offset + (spirv[p.offset] >> 16), 0, {word0(5, multiply), p.typeId, product, p.resultId, constant}}},
              2};
    for (size_t w : uses[p.resultId]) site.edits.push_back({w, 1, {product}});
    site.what = getter ? opcodeName(p.opcode) : builtInName(pointers.at(spirv[p.offset + 3]));
    out.push_back(std::move(site));
  }
  return out;
}

std::vector<Site> sites(const std::vector<uint32_t>& spirv, const Operator& o) {
  const std::vector<Instruction> code = instructions(spirv);
  std::vector<Site> out;
  if (code.empty()) return out;
  switch (o.kind) {
    case Operator::Kind::BuiltIn: return builtinSites(spirv, code, o);
    case Operator::Kind::Opcode:
      for (const Instruction& in : code)
        if (in.opcode == o.from) out.push_back(replaceWord(in.offset, (in.words << 16) | o.to));
      return out;
    case Operator::Kind::Drop:
      for (const Instruction& in : code)
        if (in.opcode == o.from) out.push_back({{{in.offset, in.words, {}}}});
      return out;
    case Operator::Kind::ExecuteSkip:
    case Operator::Kind::ExecuteRepeat:
    case Operator::Kind::ExecuteOtherPayload: return executeSites(spirv, code, o);
    case Operator::Kind::HintBits: return hintBitsSites(spirv, code, o);
    case Operator::Kind::FloatScale: return floatSites(spirv, code, o);
  }
  return out;
}

}  // namespace

const std::vector<Operator>& allOperators() {
  static const std::vector<Operator> ops = makeOperators();
  return ops;
}

size_t countSites(const std::vector<uint32_t>& spirv, const Operator& op) { return sites(spirv, op).size(); }

SiteInfo describeSite(const std::vector<uint32_t>& spirv, const Operator& op, size_t site) {
  const auto all = sites(spirv, op);
  if (site >= all.size()) return {};
  SiteInfo info;
  info.what = all[site].what;
  const std::vector<Instruction> code = instructions(spirv);
  // The function holding the site's last edit (edits before the first function add constants only).
  size_t at = 0;
  for (const Edit& e : all[site].edits) at = std::max(at, e.at);
  std::map<uint32_t, std::string> names;
  for (const Instruction& in : code)
    if (in.opcode == static_cast<uint32_t>(Op::OpName) && in.words >= 3) {
      const char* text = reinterpret_cast<const char*>(&spirv[in.offset + 2]);
      const std::string name(text, strnlen(text, (in.words - 2) * 4));
      names[spirv[in.offset + 1]] = name.substr(0, name.find('('));  // glslang: "hintFor(u1;..."
    }
  uint32_t function = 0;
  for (const Instruction& in : code) {
    if (in.offset > at) break;
    if (in.opcode == static_cast<uint32_t>(Op::OpFunction)) function = spirv[in.offset + 2];
    if (in.opcode == static_cast<uint32_t>(Op::OpFunctionEnd)) function = 0;
  }
  if (function) info.function = names.count(function) ? names[function] : "%" + std::to_string(function);
  return info;
}

std::optional<std::vector<uint32_t>> apply(const std::vector<uint32_t>& spirv, const Operator& op, size_t site) {
  auto all = sites(spirv, op);
  if (site >= all.size()) return std::nullopt;
  Site& s = all[site];
  // From the last position to the first, so that earlier positions stay valid.
  std::sort(s.edits.begin(), s.edits.end(), [](const Edit& a, const Edit& b) { return a.at > b.at; });
  std::vector<uint32_t> out = spirv;
  for (const Edit& e : s.edits) {
    out.erase(out.begin() + e.at, out.begin() + e.at + e.remove);
    out.insert(out.begin() + e.at, e.insert.begin(), e.insert.end());
  }
  out[kBoundWord] += s.newIds;
  return out;
}

}  // namespace ser::mutation

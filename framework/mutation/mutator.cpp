#include "framework/mutation/mutator.h"

#include <map>

#include <glslang/SPIRV/spirv.hpp11>

namespace ser::mutation {

namespace {

constexpr size_t kHeaderWords = 5;  // magic, version, generator, bound, schema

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

std::vector<Operator> makeOperators() {
  using spv::BuiltIn;
  using spv::Op;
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
    if (in.opcode == static_cast<uint32_t>(spv::Op::OpDecorate) && in.words >= 4 &&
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
    const auto op = static_cast<spv::Op>(in.opcode);
    const bool pointerAt3 = op == spv::Op::OpLoad || op == spv::Op::OpAccessChain ||
                            op == spv::Op::OpInBoundsAccessChain || op == spv::Op::OpPtrAccessChain;
    if (pointerAt3 && in.words >= 4 && spirv[in.offset + 3] == variable) uses.push_back(in.offset + 3);
  }
  return uses;
}

// The words to rewrite for each site of `op`, and the value each gets.
std::vector<std::pair<size_t, uint32_t>> sites(const std::vector<uint32_t>& spirv, const Operator& op) {
  const std::vector<Instruction> code = instructions(spirv);
  std::vector<std::pair<size_t, uint32_t>> out;
  if (op.kind == Operator::Kind::Opcode) {
    for (const Instruction& in : code)
      if (in.opcode == op.from) out.push_back({in.offset, (in.words << 16) | op.to});
    return out;
  }
  size_t decoration = 0;
  const uint32_t from = builtinVariable(spirv, code, op.from, &decoration);
  if (!from) return out;
  if (const uint32_t to = builtinVariable(spirv, code, op.to)) {
    // Both built-ins are read: each read of `from` reads `to` instead.
    for (size_t word : pointerUses(spirv, code, from)) out.push_back({word, to});
  } else {
    // Only `from` is declared: it becomes `to`.
    out.push_back({decoration, op.to});
  }
  return out;
}

}  // namespace

const std::vector<Operator>& allOperators() {
  static const std::vector<Operator> ops = makeOperators();
  return ops;
}

size_t countSites(const std::vector<uint32_t>& spirv, const Operator& op) { return sites(spirv, op).size(); }

std::optional<std::vector<uint32_t>> apply(const std::vector<uint32_t>& spirv, const Operator& op, size_t site) {
  const auto all = sites(spirv, op);
  if (site >= all.size()) return std::nullopt;
  std::vector<uint32_t> out = spirv;
  out[all[site].first] = all[site].second;
  return out;
}

}  // namespace ser::mutation

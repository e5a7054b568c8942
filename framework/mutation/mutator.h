// SPIR-V mutation operators: one fault at a time in the words of a module, as a driver bug would behave
// (a built-in or a hit-object getter answering with the value of its neighbour of the same type). The
// mutation driver (main.cpp) hands each mutant to compileGlsl's hook (framework/shader/compiler.h).
//
// Two kinds of operator, grouped in families of interchangeable values of one type:
//   builtin.*  a built-in variable read as another one: each load (or access chain) of the variable decorated
//              BuiltIn A is redirected to the variable decorated B; when the module has no B variable, the
//              decoration itself becomes B (spirv-val decides whether B is allowed in that stage).
//   getter.*   a hit-object getter opcode replaced by another one of the same result type (EXT and NV).
// A site is one place an operator applies (one load, one decoration, one instruction); a mutant is
// (module, operator, site). Mutants that spirv-val rejects are skipped by the driver, never run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ser::mutation {

struct Operator {
  std::string family;  // "builtin.index", "getter.t_range", ...
  std::string name;    // "InstanceId->PrimitiveId", "GetRayTMinEXT->GetRayTMaxEXT"
  enum class Kind { BuiltIn, Opcode } kind;
  uint32_t from = 0, to = 0;  // spv::BuiltIn or spv::Op values

  std::string id() const { return family + ":" + name; }
};

// Every operator: ordered pairs within each family.
const std::vector<Operator>& allOperators();

// How many sites `op` has in `spirv` (0: it does not apply).
size_t countSites(const std::vector<uint32_t>& spirv, const Operator& op);

// `spirv` with the operator applied at site `site` (0-based, < countSites), or nothing if out of range.
std::optional<std::vector<uint32_t>> apply(const std::vector<uint32_t>& spirv, const Operator& op, size_t site);

}  // namespace ser::mutation

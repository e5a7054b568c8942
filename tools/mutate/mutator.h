// SPIR-V mutation operators: one fault at a time in a module, as a driver bug would behave (a built-in or a
// hit-object getter answering with the value of its neighbour of the same type, an instruction not run or
// run twice, a wrong operand, a float a few ULPs off). The mutation driver (main.cpp) hands each mutant to
// compileGlsl's hook (framework/shader/compiler.h).
//
// Operator families (the id is "family:name"):
//   builtin.*   a built-in variable read as another one: each load (or access chain) of the variable decorated
//               BuiltIn A is redirected to the variable decorated B; when the module has no B variable, the
//               decoration itself becomes B (spirv-val decides whether B is allowed in that stage).
//   getter.*    a hit-object getter opcode replaced by another one of the same result type (EXT and NV).
//   drop.set_sbt_index
//               OpHitObjectSetShaderBindingTableRecordIndexEXT removed (it has no result: the hit object keeps
//               the record it had, and executes that record's shader).
//   execute.skip / execute.repeat  (names: ExecuteShaderNV, ExecuteShaderEXT, ReorderExecuteShaderEXT,
//               TraceReorderExecuteEXT, TraceMotionReorderExecuteEXT)
//               the execute did not run / ran twice. A plain OpHitObjectExecuteShader{NV,EXT} is removed, or
//               repeated right after itself. A fused form does more than execute, so it is not removed whole
//               (that would also drop the trace): skip replaces it by what it does but the execute,
//               OpReorderThreadWithHitObjectEXT (h[, hint, bits]) for ReorderExecuteShaderEXT, and
//               OpHitObjectTraceRay[Motion]EXT (the same trace operands) followed by that reorder for the fused
//               traces; repeat appends OpHitObjectExecuteShaderEXT (h, the same payload) after it, so the
//               trace and the reorder still run once and the execute twice.
//   execute.other_payload  (names as execute.*)
//               the payload operand of an execute (plain or fused) replaced by another variable of storage
//               class RayPayloadKHR of the module: one site per (instruction, other payload variable); a
//               module with a single payload variable has no site.
//   hint.bits   (names "+1", "-1") the hint bit count of a hinted reorder (OpReorderThreadWithHint{NV,EXT},
//               OpReorderThreadWithHitObject{NV,EXT} with a hint, OpHitObjectReorderExecuteShaderEXT,
//               OpHitObjectTraceReorderExecuteEXT, OpHitObjectTraceMotionReorderExecuteEXT with a hint) made
//               one more / one less: the operand is redirected to a new OpConstant of the same type, bits +-1
//               clamped to 0..32. Only where the bit count is an OpConstant (a bit count loaded at run time has
//               no site), and not where the clamp leaves it unchanged (0 - 1, 32 + 1).
//               EQUIVALENT BY SPECIFICATION: a coherence hint only guides how invocations are regrouped at
//               the reorder, never what an invocation computes (SPV_EXT_shader_invocation_reorder,
//               VK_EXT_ray_tracing_invocation_reorder; under reordering hint NONE nothing is regrouped at
//               all), and the grouping itself is left to the implementation: only a quality measure can see
//               it (ser.*.reorder.activity's coherence: a QualityWarning, never a Fail). No conformant driver
//               makes a case fail on these mutants. Operator::equivalentBySpec says so; the driver scores
//               them as equivalent when they survive and reports a kill as a finding (a case that depends
//               on the hint, or a driver whose results do).
//   float.ulp   (names "4ulp": x * (1 + 4 * 2^-23), which moves a float by 4 to 8 ULPs: bit-exact checks
//               must kill it; "rel1e-3": x * (1 + 1e-3): every check with a tolerance must kill it)
//               a float a driver returns, perturbed: the value of a hit-object float getter
//               (GetRayTMin/TMax, Get{World,Object}Ray{Origin,Direction}, GetObjectToWorld/WorldToObject, EXT
//               and NV) or of an OpLoad of a float built-in (RayTmin, RayTmax (= gl_HitTEXT), HitTNV, World /
//               ObjectRay Origin / Direction, ObjectToWorld, WorldToObject; the variable or an access chain
//               into it) is multiplied by the factor (OpFMul for a scalar, OpVectorTimesScalar for a vector,
//               OpMatrixTimesScalar for a matrix) right after the producing instruction, and every use of the
//               original result id in the function bodies reads the product instead. A new float constant
//               (before the first OpFunction) and the product's id raise the id bound by 2. Zeros stay zero
//               (a multiply, no added offset: an offset large enough to be seen beside a tolerance would
//               not be "a few ULPs" for small values): a value that is 0 on every ray a case checks
//               (e.g. t-min 0 everywhere) cannot be killed there.
// A site is one place an operator applies (one load, one decoration, one instruction, one (instruction,
// payload) pair); a mutant is (module, operator, site). Mutants that spirv-val rejects are skipped by the
// driver, never run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ser::mutation {

struct Operator {
  std::string family;  // "builtin.index", "getter.t_range", "execute.skip", "float.ulp", ...
  std::string name;    // "InstanceId->PrimitiveId", "GetRayTMinEXT->GetRayTMaxEXT", "ExecuteShaderNV", "4ulp"
  enum class Kind {
    BuiltIn,              // from -> to: spv::BuiltIn values
    Opcode,               // from -> to: spv::Op values
    Drop,                 // from: the opcode (of an instruction without result) removed
    ExecuteSkip,          // from: the execute opcode (plain or fused)
    ExecuteRepeat,        // from: the execute opcode
    ExecuteOtherPayload,  // from: the execute opcode
    HintBits,             // delta: added to the hint bit count
    FloatScale,           // factor: what the value is multiplied by
  } kind;
  uint32_t from = 0, to = 0;
  int32_t delta = 0;
  float factor = 1.0f;
  // Not empty: every mutant of this operator is equivalent by specification; why.
  std::string equivalentBySpec;

  std::string id() const { return family + ":" + name; }
};

// Every operator: ordered pairs within each builtin / getter family, then the others.
const std::vector<Operator>& allOperators();

// How many sites `op` has in `spirv` (0: it does not apply).
size_t countSites(const std::vector<uint32_t>& spirv, const Operator& op);

// What a site is, for equivalence rules and reports: the function holding it (its OpName up to '(', e.g.
// "hintFor"; empty for a module-wide change such as a built-in decoration) and, for float.ulp, the getter or
// built-in perturbed ("GetWorldToObjectNV", "ObjectToWorld").
struct SiteInfo {
  std::string function, what;
};
SiteInfo describeSite(const std::vector<uint32_t>& spirv, const Operator& op, size_t site);

// `spirv` with the operator applied at site `site` (0-based, < countSites), or nothing if out of range. The
// result may differ from `spirv` in more than one word, and in length (instructions removed or added, new
// ids in the bound).
std::optional<std::vector<uint32_t>> apply(const std::vector<uint32_t>& spirv, const Operator& op, size_t site);

}  // namespace ser::mutation

// The operators on real modules of the suite: each applies where its built-in, getter or instruction is
// used, the mutant is exactly the intended change (one word for the built-in, getter and payload operators;
// an instruction removed, repeated or replaced; a new constant and a multiply with every use redirected) and
// passes spirv-val, or is rejected where the stage does not allow it.
#include <algorithm>
#include <bit>
#include <deque>
#include <map>
#include <set>
#include <sstream>

#include <glslang/SPIRV/spirv.hpp11>
#include <gtest/gtest.h>
#include <spirv-tools/libspirv.hpp>

#include "tools/mutate/mutator.h"
#include "tools/mutate/score.h"
#include "framework/vk/shader_program.h"
#include "framework/ser/activity.h"
#include "framework/ser/probe.h"
#include "framework/ser/reorder.h"
#include "framework/ser/row_pipelines.h"
#include "framework/shader/compiler.h"
#include "framework/shader/templates.h"

namespace ser::mutation {
namespace {

using spv::Op;
using Words = std::vector<uint32_t>;

std::vector<uint32_t> compileFile(const std::string& file, VkShaderStageFlagBits stage, const Substitutions& subs = {}) {
  return compileGlsl(instantiateFile(file, subs), stage, file);
}

// The probe's ray generation shader (or shader `index` of the probe pipeline).
Words compileProbe(const ProbeKey& key, size_t index = 0) {
  const ShaderModule s = probeShaders(key)[index];
  return compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file);
}

// The probe's ray generation shader with one statement of its source replaced: forms no case uses, or
// constant operands where the probe reads a buffer. `extension` goes right after the #version line.
Words compileProbeEdited(const ProbeKey& key, const std::string& from, const std::string& to,
                         const std::string& extension = "") {
  const ShaderModule s = probeShaders(key)[0];
  std::string text = instantiateFile(s.file, s.subs);
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in " + s.file);
  text.replace(at, from.size(), to);
  if (!extension.empty()) text.insert(text.find('\n') + 1, extension + "\n");
  return compileGlsl(text, s.stage, s.file);
}

size_t differingWords(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

Operator find(const std::string& id) {  // by value: no reference into a temporary
  for (const Operator& op : allOperators())
    if (op.id() == id) return op;
  throw std::runtime_error("no operator " + id);
}

// The module's instructions, decoded here independently of the mutator.
struct Inst {
  size_t offset;
  uint32_t opcode;
  Words words;  // all of them, the opcode word first
};
std::vector<Inst> decode(const Words& spirv) {
  std::vector<Inst> out;
  for (size_t i = 5; i < spirv.size();) {
    const uint32_t n = spirv[i] >> 16;
    if (n == 0 || i + n > spirv.size()) throw std::runtime_error("malformed module");
    out.push_back({i, spirv[i] & 0xFFFFu, Words(spirv.begin() + i, spirv.begin() + i + n)});
    i += n;
  }
  return out;
}
size_t countOpcode(const Words& spirv, Op opcode) {
  const auto code = decode(spirv);
  return std::count_if(code.begin(), code.end(), [&](const Inst& in) { return in.opcode == uint32_t(opcode); });
}
// The instructions with `opcode`, in order.
std::vector<Inst> withOpcode(const Words& spirv, Op opcode) {
  std::vector<Inst> out;
  for (const Inst& in : decode(spirv))
    if (in.opcode == uint32_t(opcode)) out.push_back(in);
  return out;
}
size_t firstFunctionIndex(const std::vector<Inst>& code) {
  for (size_t k = 0; k < code.size(); ++k)
    if (code[k].opcode == uint32_t(Op::OpFunction)) return k;
  return code.size();
}
std::vector<uint32_t> payloadVariables(const Words& spirv) {
  std::vector<uint32_t> out;
  for (const Inst& in : withOpcode(spirv, Op::OpVariable))
    if (in.words[3] == uint32_t(spv::StorageClass::RayPayloadKHR)) out.push_back(in.words[2]);
  return out;
}

// `spirv` with `words` words at `at` replaced by `insert`.
Words spliced(Words spirv, size_t at, size_t words, const Words& insert) {
  spirv.erase(spirv.begin() + at, spirv.begin() + at + words);
  spirv.insert(spirv.begin() + at, insert.begin(), insert.end());
  return spirv;
}

// Every built-in operator applies to the capture closest-hit shader (it reads all of them); the hit-object
// operators do not (it uses none).
TEST(Mutator, EveryBuiltinOperatorAppliesOnceToCaptureClosestHit) {
  const auto spirv = compileFile("capture_triangle.rchit", VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR);
  size_t builtinOps = 0;
  for (const Operator& op : allOperators()) {
    if (op.kind == Operator::Kind::FloatScale) continue;  // FloatUlpScalesEveryFloatBuiltInLoad
    if (op.kind != Operator::Kind::BuiltIn) {
      EXPECT_EQ(countSites(spirv, op), 0u) << op.id();
      continue;
    }
    ++builtinOps;
    // gl_HitTEXT is BuiltIn RayTmaxKHR too: two loads of that variable, one of every other.
    const size_t n = countSites(spirv, op);
    ASSERT_EQ(n, op.from == static_cast<uint32_t>(spv::BuiltIn::RayTmaxKHR) ? 2u : 1u) << op.id();
    for (size_t site = 0; site < n; ++site) {
      const auto mutated = apply(spirv, op, site);
      ASSERT_TRUE(mutated);
      ASSERT_EQ(mutated->size(), spirv.size());
      EXPECT_EQ(differingWords(spirv, *mutated), 1u) << op.id();
      EXPECT_NO_THROW(validateSpirv(*mutated, op.id()));
    }
    EXPECT_FALSE(apply(spirv, op, n));
  }
  EXPECT_EQ(builtinOps, 12u + 2 + 2 + 2 + 2);  // ordered pairs: 4 indices, then four pairs
}

// The miss shader has no object space: turning its world-origin variable into the object origin is
// a module spirv-val rejects (the driver skips such mutants); t-min <-> t-max redirects a load.
TEST(Mutator, MissShaderObjectSpaceMutantsAreInvalid) {
  const auto spirv = compileFile("capture.rmiss", VK_SHADER_STAGE_MISS_BIT_KHR);
  for (const Operator& op : allOperators()) {
    if (op.id() == "builtin.origin:WorldRayOrigin->ObjectRayOrigin") {
      ASSERT_EQ(countSites(spirv, op), 1u);
      EXPECT_THROW(validateSpirv(*apply(spirv, op, 0), "miss"), ShaderError);
    }
    if (op.id() == "builtin.t_range:RayTmin->RayTmax") {
      ASSERT_EQ(countSites(spirv, op), 1u);
      EXPECT_NO_THROW(validateSpirv(*apply(spirv, op, 0), "miss"));
    }
    if (op.family == "builtin.index") {
      EXPECT_EQ(countSites(spirv, op), 0u) << op.id();
    }
  }
}

// Hit-object getters, both dialects: each getter family applies to the probe's ray generation shader and
// its mutants validate.
TEST(Mutator, GetterOperatorsApplyToProbeInBothDialects) {
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    const auto spirv = compileProbe({d, Construct::Trace, Stage::Raygen});
    const std::string suffix = d == Dialect::Ext ? "EXT" : "NV";
    size_t applied = 0;
    for (const Operator& op : allOperators()) {
      if (op.kind != Operator::Kind::Opcode || op.name.find(suffix + "->") == std::string::npos) continue;
      const size_t n = countSites(spirv, op);
      for (size_t site = 0; site < n; ++site) {
        const auto mutated = apply(spirv, op, site);
        ASSERT_TRUE(mutated);
        EXPECT_EQ(differingWords(spirv, *mutated), 1u) << op.id();
        EXPECT_NO_THROW(validateSpirv(*mutated, op.id())) << op.id();
      }
      applied += n > 0;
    }
    EXPECT_GE(applied, 12u + 2 + 2 + 2 + 2 + 2) << suffix;
  }
}

TEST(Mutator, RejectsWordsThatAreNotAModule) {
  for (const Operator& op : allOperators()) EXPECT_EQ(countSites({1, 2, 3}, op), 0u) << op.id();
}

TEST(Mutator, OperatorIdsAreUniqueAndOnlyHintBitsIsEquivalentBySpec) {
  std::set<std::string> ids;
  for (const Operator& op : allOperators()) {
    EXPECT_TRUE(ids.insert(op.id()).second) << op.id();
    EXPECT_EQ(!op.equivalentBySpec.empty(), op.family == "hint.bits") << op.id();
  }
  for (const char* id : {"drop.set_sbt_index:SetShaderBindingTableRecordIndexEXT", "execute.skip:ExecuteShaderNV",
                         "execute.skip:ExecuteShaderEXT", "execute.skip:ReorderExecuteShaderEXT",
                         "execute.skip:TraceReorderExecuteEXT", "execute.skip:TraceMotionReorderExecuteEXT",
                         "execute.repeat:ExecuteShaderNV", "execute.repeat:TraceReorderExecuteEXT",
                         "execute.other_payload:ExecuteShaderEXT", "execute.other_payload:TraceMotionReorderExecuteEXT",
                         "hint.bits:+1", "hint.bits:-1", "float.ulp:4ulp", "float.ulp:rel1e-3"})
    EXPECT_TRUE(ids.count(id)) << id;
}

// drop.set_sbt_index: the probe's set-SBT-index construction (EXT) loses exactly its set instruction.
TEST(Mutator, DropSetSbtIndexRemovesTheInstruction) {
  const Operator op = find("drop.set_sbt_index:SetShaderBindingTableRecordIndexEXT");
  const auto spirv = compileProbe({Dialect::Ext, Construct::TraceSetSbtIndex, Stage::Raygen});
  const auto sets = withOpcode(spirv, Op::OpHitObjectSetShaderBindingTableRecordIndexEXT);
  ASSERT_EQ(sets.size(), 1u);
  ASSERT_EQ(countSites(spirv, op), 1u);
  const auto mutated = apply(spirv, op, 0);
  ASSERT_TRUE(mutated);
  EXPECT_EQ(*mutated, spliced(spirv, sets[0].offset, 3, {}));
  EXPECT_EQ(countOpcode(*mutated, Op::OpHitObjectSetShaderBindingTableRecordIndexEXT), 0u);
  EXPECT_NO_THROW(validateSpirv(*mutated, op.id()));
  EXPECT_FALSE(apply(spirv, op, 1));
  // No site where nothing sets the index.
  EXPECT_EQ(countSites(compileProbe({Dialect::Ext, Construct::Trace, Stage::Raygen}), op), 0u);
  EXPECT_EQ(countSites(compileProbe({Dialect::Nv, Construct::Trace, Stage::Raygen}), op), 0u);
}

// execute.skip / execute.repeat on the plain execute, both dialects, in ray generation and closest-hit.
TEST(Mutator, ExecuteSkipAndRepeatOfThePlainExecute) {
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    const std::string suffix = d == Dialect::Ext ? "EXT" : "NV", other = d == Dialect::Ext ? "NV" : "EXT";
    const Op execute = d == Dialect::Ext ? Op::OpHitObjectExecuteShaderEXT : Op::OpHitObjectExecuteShaderNV;
    for (Stage stage : {Stage::Raygen, Stage::ClosestHit}) {
      // The closest-hit probe's executing shader is the triangle closest-hit (index 2).
      const auto spirv = compileProbe({d, Construct::Trace, stage}, stage == Stage::Raygen ? 0 : 2);
      const std::string what = suffix + (stage == Stage::Raygen ? " raygen" : " closest-hit");
      const auto executes = withOpcode(spirv, execute);
      ASSERT_EQ(executes.size(), 1u) << what;
      const Inst& ex = executes[0];
      ASSERT_EQ(ex.words.size(), 3u);

      const Operator skip = find("execute.skip:ExecuteShader" + suffix);
      ASSERT_EQ(countSites(spirv, skip), 1u) << what;
      const auto skipped = apply(spirv, skip, 0);
      EXPECT_EQ(*skipped, spliced(spirv, ex.offset, 3, {})) << what;
      EXPECT_EQ(countOpcode(*skipped, execute), 0u);
      EXPECT_NO_THROW(validateSpirv(*skipped, skip.id())) << what;

      const Operator repeat = find("execute.repeat:ExecuteShader" + suffix);
      ASSERT_EQ(countSites(spirv, repeat), 1u) << what;
      const auto repeated = apply(spirv, repeat, 0);
      EXPECT_EQ(*repeated, spliced(spirv, ex.offset + 3, 0, ex.words)) << what;  // itself, right after itself
      EXPECT_EQ(countOpcode(*repeated, execute), 2u);
      EXPECT_NO_THROW(validateSpirv(*repeated, repeat.id())) << what;

      // The other dialect's operators and the fused forms do not apply.
      for (const char* fam : {"execute.skip:", "execute.repeat:", "execute.other_payload:"}) {
        EXPECT_EQ(countSites(spirv, find(fam + std::string("ExecuteShader") + other)), 0u) << what;
        EXPECT_EQ(countSites(spirv, find(fam + std::string("ReorderExecuteShaderEXT"))), 0u) << what;
        EXPECT_EQ(countSites(spirv, find(fam + std::string("TraceReorderExecuteEXT"))), 0u) << what;
      }
    }
  }
}

// The fused EXT forms: skip keeps what they do besides executing (the reorder, the trace), repeat executes
// once more right after them.
TEST(Mutator, ExecuteSkipAndRepeatOfTheFusedForms) {
  struct Form {
    ProbeReorder reorder;
    Op opcode;
    const char* name;
    size_t words;        // of the fused instruction
    size_t payloadWord;  // in it
    Op trace;            // what skip leaves before the reorder (Max: nothing)
  };
  const Form forms[] = {
      {ProbeReorder::ReorderExecute, Op::OpHitObjectReorderExecuteShaderEXT, "ReorderExecuteShaderEXT", 3, 2, Op::Max},
      {ProbeReorder::ReorderExecuteHint, Op::OpHitObjectReorderExecuteShaderEXT, "ReorderExecuteShaderEXT", 5, 2, Op::Max},
      {ProbeReorder::TraceReorderExecute, Op::OpHitObjectTraceReorderExecuteEXT, "TraceReorderExecuteEXT", 13, 12,
       Op::OpHitObjectTraceRayEXT},
      {ProbeReorder::TraceReorderExecuteHint, Op::OpHitObjectTraceReorderExecuteEXT, "TraceReorderExecuteEXT", 15, 12,
       Op::OpHitObjectTraceRayEXT},
  };
  for (const Form& f : forms) {
    const auto spirv = compileProbe({Dialect::Ext, Construct::Trace, Stage::Raygen, f.reorder});
    const std::string what = probeReorderName(f.reorder);
    const auto fused = withOpcode(spirv, f.opcode);
    ASSERT_EQ(fused.size(), 1u) << what;
    const Inst& in = fused[0];
    ASSERT_EQ(in.words.size(), f.words) << what;
    const bool hinted = f.words == (f.trace == Op::Max ? 5u : 15u);
    EXPECT_EQ(countOpcode(spirv, Op::OpHitObjectExecuteShaderEXT), 0u) << what;

    const Operator skip = find(std::string("execute.skip:") + f.name);
    ASSERT_EQ(countSites(spirv, skip), 1u) << what;
    Words rest;
    if (f.trace != Op::Max) {
      rest.push_back((13u << 16) | uint32_t(f.trace));
      rest.insert(rest.end(), in.words.begin() + 1, in.words.begin() + 13);  // h, as, ..., tmax, payload
    }
    rest.push_back(((hinted ? 4u : 2u) << 16) | uint32_t(Op::OpReorderThreadWithHitObjectEXT));
    rest.push_back(in.words[1]);
    if (hinted) rest.insert(rest.end(), in.words.end() - 2, in.words.end());  // the same hint and bits
    const auto skipped = apply(spirv, skip, 0);
    EXPECT_EQ(*skipped, spliced(spirv, in.offset, in.words.size(), rest)) << what;
    EXPECT_EQ(countOpcode(*skipped, f.opcode), 0u) << what;
    EXPECT_NO_THROW(validateSpirv(*skipped, skip.id())) << what;

    const Operator repeat = find(std::string("execute.repeat:") + f.name);
    ASSERT_EQ(countSites(spirv, repeat), 1u) << what;
    const Words again = {(3u << 16) | uint32_t(Op::OpHitObjectExecuteShaderEXT), in.words[1], in.words[f.payloadWord]};
    const auto repeated = apply(spirv, repeat, 0);
    EXPECT_EQ(*repeated, spliced(spirv, in.offset + in.words.size(), 0, again)) << what;
    EXPECT_EQ(countOpcode(*repeated, f.opcode), 1u) << what;
    EXPECT_NO_THROW(validateSpirv(*repeated, repeat.id())) << what;
  }
}

// The motion form (no case uses it yet): the probe's fused trace with a time in place of its own.
TEST(Mutator, ExecuteOperatorsOnTheFusedMotionTrace) {
  for (bool hinted : {false, true}) {
    const auto spirv = compileProbeEdited(
        {Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::TraceReorderExecute},
        "hoTraceReorderExecute(TRACE_ARGS, EXEC_LOCATION);",
        std::string("hitObjectTraceMotionReorderExecuteEXT(TRACE_ARGS, 0.5") + (hinted ? ", 7u, 9u" : "") +
            ", EXEC_LOCATION);",
        "#extension GL_NV_ray_tracing_motion_blur : require");
    const auto fused = withOpcode(spirv, Op::OpHitObjectTraceMotionReorderExecuteEXT);
    ASSERT_EQ(fused.size(), 1u);
    const Inst& in = fused[0];
    ASSERT_EQ(in.words.size(), hinted ? 16u : 14u);

    const Operator skip = find("execute.skip:TraceMotionReorderExecuteEXT");
    ASSERT_EQ(countSites(spirv, skip), 1u);
    Words rest = {(14u << 16) | uint32_t(Op::OpHitObjectTraceRayMotionEXT)};
    rest.insert(rest.end(), in.words.begin() + 1, in.words.begin() + 14);  // ..., tmax, time, payload
    rest.push_back(((hinted ? 4u : 2u) << 16) | uint32_t(Op::OpReorderThreadWithHitObjectEXT));
    rest.push_back(in.words[1]);
    if (hinted) rest.insert(rest.end(), in.words.end() - 2, in.words.end());
    const auto skipped = apply(spirv, skip, 0);
    EXPECT_EQ(*skipped, spliced(spirv, in.offset, in.words.size(), rest));
    EXPECT_NO_THROW(validateSpirv(*skipped, skip.id()));

    const Operator repeat = find("execute.repeat:TraceMotionReorderExecuteEXT");
    const auto repeated = apply(spirv, repeat, 0);
    EXPECT_EQ(*repeated, spliced(spirv, in.offset + in.words.size(), 0,
                                 {(3u << 16) | uint32_t(Op::OpHitObjectExecuteShaderEXT), in.words[1], in.words[13]}));
    EXPECT_NO_THROW(validateSpirv(*repeated, repeat.id()));

    const Operator other = find("execute.other_payload:TraceMotionReorderExecuteEXT");
    const auto payloads = payloadVariables(spirv);
    ASSERT_EQ(countSites(spirv, other), payloads.size() - 1);
    for (size_t site = 0; site < payloads.size() - 1; ++site) {
      const auto mutated = apply(spirv, other, site);
      ASSERT_EQ(differingWords(spirv, *mutated), 1u);
      EXPECT_NE((*mutated)[in.offset + 13], in.words[13]);
      EXPECT_NO_THROW(validateSpirv(*mutated, other.id()));
    }

    if (hinted) {
      const Operator bits = find("hint.bits:+1");
      ASSERT_EQ(countSites(spirv, bits), 1u);
      const auto mutated = apply(spirv, bits, 0);
      const auto after = withOpcode(*mutated, Op::OpHitObjectTraceMotionReorderExecuteEXT);
      ASSERT_EQ(after.size(), 1u);
      EXPECT_EQ(after[0].words[15], spirv[3]);  // the new constant
      EXPECT_NO_THROW(validateSpirv(*mutated, bits.id()));
    }
  }
}

// execute.other_payload: each execute, one site per other RayPayloadKHR variable; exactly the payload operand
// changes.
TEST(Mutator, ExecuteOtherPayloadTakesEachOtherPayloadVariable) {
  struct Module {
    ProbeKey key;
    Op opcode;
    const char* name;
    size_t payloadWord;
  };
  const Module modules[] = {
      {{Dialect::Ext, Construct::Trace, Stage::Raygen}, Op::OpHitObjectExecuteShaderEXT, "ExecuteShaderEXT", 2},
      {{Dialect::Nv, Construct::Trace, Stage::Raygen}, Op::OpHitObjectExecuteShaderNV, "ExecuteShaderNV", 2},
      {{Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::None, true}, Op::OpHitObjectExecuteShaderEXT,
       "ExecuteShaderEXT", 2},
      {{Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::ReorderExecuteHint},
       Op::OpHitObjectReorderExecuteShaderEXT, "ReorderExecuteShaderEXT", 2},
      {{Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::TraceReorderExecuteHint},
       Op::OpHitObjectTraceReorderExecuteEXT, "TraceReorderExecuteEXT", 12},
  };
  for (const Module& m : modules) {
    const auto spirv = compileProbe(m.key);
    const std::string what = m.key.name();
    const auto executes = withOpcode(spirv, m.opcode);
    ASSERT_EQ(executes.size(), 1u) << what;
    const uint32_t used = executes[0].words[m.payloadWord];
    std::vector<uint32_t> others = payloadVariables(spirv);
    ASSERT_EQ(others.size(), 3u) << what;  // ser_probe.rgen's payload, the execute's and the trace's
    ASSERT_EQ(std::count(others.begin(), others.end(), used), 1);
    others.erase(std::find(others.begin(), others.end(), used));

    const Operator op = find(std::string("execute.other_payload:") + m.name);
    ASSERT_EQ(countSites(spirv, op), 2u) << what;
    for (size_t site = 0; site < 2; ++site) {
      const auto mutated = apply(spirv, op, site);
      ASSERT_TRUE(mutated);
      Words expected = spirv;
      expected[executes[0].offset + m.payloadWord] = others[site];
      EXPECT_EQ(*mutated, expected) << what << " site " << site;
      EXPECT_NO_THROW(validateSpirv(*mutated, op.id())) << what;
    }
    EXPECT_FALSE(apply(spirv, op, 2));
  }
  // The activity shader has a single payload variable: no site.
  const ShaderModule a = activityShaders(Dialect::Ext, ActivityMode::HitObject, false)[0];
  const auto activity = compileFile(a.file, a.stage, a.subs);
  ASSERT_EQ(payloadVariables(activity).size(), 1u);
  ASSERT_EQ(countOpcode(activity, Op::OpHitObjectExecuteShaderEXT), 1u);
  EXPECT_EQ(countSites(activity, find("execute.other_payload:ExecuteShaderEXT")), 0u);
}

// hint.bits: the bit count of each hinted reorder whose count is a constant moves by one, through a new
// constant (placed before the first function, the bound raised by one); the hint is untouched.
TEST(Mutator, HintBitsMovesTheConstantBitCountByOne) {
  const Operator plus = find("hint.bits:+1");
  const Operator minus = find("hint.bits:-1");
  EXPECT_FALSE(plus.equivalentBySpec.empty());
  // Checks `op` on `spirv`: the sites are the `hinted` instructions (opcode, bits word) in order, with
  // bit counts `from` -> `to`.
  const auto check = [](const Words& spirv, const Operator& op, Op opcode, size_t bitsWord,
                        const std::vector<std::pair<uint32_t, uint32_t>>& change, const std::string& what) {
    const auto code = decode(spirv);
    std::map<uint32_t, Inst> constants;
    for (const Inst& in : code)
      if (in.opcode == uint32_t(Op::OpConstant)) constants.emplace(in.words[2], in);
    ASSERT_EQ(countSites(spirv, op), change.size()) << what << " " << op.id();
    const size_t before = code[firstFunctionIndex(code)].offset;
    const auto reorders = withOpcode(spirv, opcode);
    // The sites' instructions: the hinted reorders whose count is a constant that moves.
    std::vector<Inst> hinted;
    for (const Inst& in : reorders) {
      if (in.words.size() <= bitsWord) continue;  // no hint
      const auto c = constants.find(in.words[bitsWord]);
      if (c == constants.end()) continue;
      const int64_t v = int64_t(c->second.words[3]) + op.delta;
      if (v >= 0 && v <= 32) hinted.push_back(in);
    }
    ASSERT_EQ(hinted.size(), change.size()) << what;
    for (size_t site = 0; site < change.size(); ++site) {
      const auto mutated = apply(spirv, op, site);
      ASSERT_TRUE(mutated);
      const Inst& in = hinted[site];
      const Inst& old = constants.at(in.words[bitsWord]);
      EXPECT_EQ(old.words[3], change[site].first) << what << " site " << site;
      const uint32_t id = spirv[3];
      // Expected: the constant inserted, the bound raised, the reorder's bit count renamed.
      Words expected = spirv;
      expected[in.offset + bitsWord] = id;
      expected = spliced(expected, before, 0, {(4u << 16) | uint32_t(Op::OpConstant), old.words[1], id, change[site].second});
      expected[3] = id + 1;
      EXPECT_EQ(*mutated, expected) << what << " site " << site;
      EXPECT_NO_THROW(validateSpirv(*mutated, op.id())) << what;
    }
  };
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    const std::string dn = dialectName(d);
    const Op withHint = d == Dialect::Ext ? Op::OpReorderThreadWithHintEXT : Op::OpReorderThreadWithHintNV;
    const Op withObject = d == Dialect::Ext ? Op::OpReorderThreadWithHitObjectEXT : Op::OpReorderThreadWithHitObjectNV;
    // reorderThread(pcgHash(i), 3u); reorderThread(pcgHash(i + 1u), 16u); reorderThread(0u, 0u): 0 - 1 has no site.
    const ShaderModule repeated = reorderShader({d, ReorderShape::Repeated, false});
    const auto r = compileFile(repeated.file, repeated.stage, repeated.subs);
    ASSERT_EQ(countOpcode(r, withHint), 3u);
    check(r, plus, withHint, 2, {{3, 4}, {16, 17}, {0, 1}}, dn + " reorder.repeated");
    check(r, minus, withHint, 2, {{3, 2}, {16, 15}}, dn + " reorder.repeated");
    // The loop: reorderThread(pcgHash(i + k), 4u).
    const ShaderModule loop = reorderShader({d, ReorderShape::Loop, false});
    const auto l = compileFile(loop.file, loop.stage, loop.subs);
    check(l, plus, withHint, 2, {{4, 5}}, dn + " reorder.loop");
    check(l, minus, withHint, 2, {{4, 3}}, dn + " reorder.loop");
    // The bit count read from a buffer: no site.
    const ShaderModule hint = reorderShader({d, ReorderShape::Hint, false});
    const auto h = compileFile(hint.file, hint.stage, hint.subs);
    ASSERT_EQ(countOpcode(h, withHint), 1u);
    EXPECT_EQ(countSites(h, plus), 0u);
    EXPECT_EQ(countSites(h, minus), 0u);
    EXPECT_EQ(countSites(compileProbe({d, Construct::Trace, Stage::Raygen, ProbeReorder::ThreadHint}), plus), 0u);
    // The activity shader: reorderThread(h, key, 4u), and reorderThread(key, 4u).
    const ShaderModule ah = activityShaders(d, ActivityMode::HitObjectHint, false)[0];
    const auto a = compileFile(ah.file, ah.stage, ah.subs);
    check(a, plus, withObject, 3, {{kActivityHintBits, kActivityHintBits + 1}}, dn + " activity.hit_object_hint");
    check(a, minus, withObject, 3, {{kActivityHintBits, kActivityHintBits - 1}}, dn + " activity.hit_object_hint");
    const ShaderModule ao = activityShaders(d, ActivityMode::HintOnly, false)[0];
    check(compileFile(ao.file, ao.stage, ao.subs), plus, withHint, 2, {{kActivityHintBits, kActivityHintBits + 1}},
          dn + " activity.hint_only");
    // No hint, no site.
    const ShaderModule an = activityShaders(d, ActivityMode::HitObject, false)[0];
    EXPECT_EQ(countSites(compileFile(an.file, an.stage, an.subs), plus), 0u);
  }
  // The fused EXT forms with a constant bit count in place of the probe's hint and count.
  const auto re = compileProbeEdited({Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::ReorderExecuteHint},
                                     "hoReorderExecute(h, hintFor(i, h), reorderBits, EXEC_LOCATION);",
                                     "hoReorderExecute(h, 7u, 5u, EXEC_LOCATION);");
  check(re, plus, Op::OpHitObjectReorderExecuteShaderEXT, 4, {{5, 6}}, "reorder_execute_hint");
  check(re, minus, Op::OpHitObjectReorderExecuteShaderEXT, 4, {{5, 4}}, "reorder_execute_hint");
  const auto tre = compileProbeEdited(
      {Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::TraceReorderExecuteHint},
      "hoTraceReorderExecute(TRACE_ARGS, hintFor(i, h), reorderBits, EXEC_LOCATION);",
      "hoTraceReorderExecute(TRACE_ARGS, 7u, 32u, EXEC_LOCATION);");
  check(tre, plus, Op::OpHitObjectTraceReorderExecuteEXT, 14, {}, "trace_reorder_execute_hint");  // 32 + 1: clamped
  check(tre, minus, Op::OpHitObjectTraceReorderExecuteEXT, 14, {{32, 31}}, "trace_reorder_execute_hint");
  // The probe's own fused forms read the count from a buffer.
  EXPECT_EQ(countSites(compileProbe({Dialect::Ext, Construct::Trace, Stage::Raygen, ProbeReorder::TraceReorderExecuteHint}),
                       minus),
            0u);
}

// --- float.ulp ---

std::string disassemble(const Words& spirv) {
  spvtools::SpirvTools tools(SPV_ENV_UNIVERSAL_1_6);
  std::string text;
  if (!tools.Disassemble(spirv, &text, SPV_BINARY_TO_TEXT_OPTION_NO_HEADER))
    throw std::runtime_error("cannot disassemble");
  return text;
}
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
// `line` with every token "%from" (an id operand) replaced by "%to".
std::string renamed(const std::string& line, uint32_t from, uint32_t to) {
  std::istringstream in(line);
  std::string out, token;
  while (in >> token) out += (out.empty() ? "" : " ") + (token == "%" + std::to_string(from) ? "%" + std::to_string(to) : token);
  return out;
}
std::string normalized(const std::string& line) { return renamed(line, 0, 0); }

// The operators' factors, exactly: 1 + 4 * 2^-23 (4 ULPs of 1) and 1.001f.
TEST(Mutator, FloatUlpFactors) {
  EXPECT_EQ(std::bit_cast<uint32_t>(find("float.ulp:4ulp").factor), 0x3F800004u);
  EXPECT_EQ(find("float.ulp:rel1e-3").factor, 1.001f);
  EXPECT_EQ(std::bit_cast<uint32_t>(find("float.ulp:rel1e-3").factor), 0x3F8020C5u);
}

// What a float.ulp site multiplies: a getter, or a load of a float built-in.
struct Producer {
  Op opcode;
  Op multiply;
  spv::BuiltIn builtIn = spv::BuiltIn::Max;  // a load's: the built-in its pointer is
};
Producer load(spv::BuiltIn b, Op multiply) { return {Op::OpLoad, multiply, b}; }

// Checks every site of float.ulp operator `op` on `spirv`: the expected producers in module order (opcode,
// multiply, the built-in a load reads), a new constant with the factor before the first function, the
// multiply right after the producer, every use of the original in the function bodies renamed to the product
// (compared as disassembly), the bound raised by 2, spirv-val passes.
void checkFloatSites(const Words& spirv, const Operator& op, const std::vector<Producer>& producers,
                     const std::string& what) {
  ASSERT_EQ(countSites(spirv, op), producers.size()) << what << " " << op.id();
  const auto code = decode(spirv);
  const std::vector<std::string> original = lines(disassemble(spirv));
  // The disassembly has one line per instruction, in order.
  ASSERT_EQ(original.size(), code.size());
  const size_t functions = firstFunctionIndex(code);
  std::map<uint32_t, uint32_t> builtInOf;  // variable -> BuiltIn
  for (const Inst& in : code)
    if (in.opcode == uint32_t(Op::OpDecorate) && in.words[2] == uint32_t(spv::Decoration::BuiltIn))
      builtInOf[in.words[1]] = in.words[3];
  size_t previous = 0;
  for (size_t site = 0; site < producers.size(); ++site) {
    const Producer& want = producers[site];
    const auto mutated = apply(spirv, op, site);
    ASSERT_TRUE(mutated);
    const uint32_t constant = spirv[3], product = constant + 1;
    EXPECT_EQ((*mutated)[3], spirv[3] + 2) << what;
    const auto mcode = decode(*mutated);
    ASSERT_EQ(mcode.size(), code.size() + 2) << what;
    // The constant: the instruction before the first function.
    const Inst& c = mcode[functions];
    EXPECT_EQ(c.opcode, uint32_t(Op::OpConstant)) << what;
    EXPECT_EQ(c.words[2], constant);
    EXPECT_EQ(c.words[3], std::bit_cast<uint32_t>(op.factor));
    // The product: where it is defined; the instruction before it is the producer.
    size_t at = 0;
    for (size_t k = functions + 1; k < mcode.size(); ++k)
      if (mcode[k].words.size() >= 3 && mcode[k].opcode == uint32_t(want.multiply) && mcode[k].words[2] == product)
        at = k;
    ASSERT_GT(at, functions + 1) << what << " site " << site << ": no product";
    const Inst& mul = mcode[at];
    const Inst& producer = mcode[at - 1];
    const size_t k0 = at - 2;  // the producer's index in the original (the constant came before it)
    EXPECT_EQ(producer.words, code[k0].words);
    EXPECT_EQ(producer.opcode, uint32_t(want.opcode)) << what << " site " << site;
    if (want.opcode == Op::OpLoad) {
      EXPECT_EQ(builtInOf[producer.words[3]], uint32_t(want.builtIn)) << what << " site " << site;
    }
    EXPECT_GT(k0, previous) << what << " site " << site << ": sites in module order";
    previous = k0;
    ASSERT_EQ(mul.words.size(), 5u);
    EXPECT_EQ(mul.words[1], producer.words[1]) << "the product has the producer's type";
    EXPECT_EQ(mul.words[3], producer.words[2]) << "it multiplies the producer's result";
    EXPECT_EQ(mul.words[4], constant);
    uint32_t scalar = producer.words[1];  // the constant's type: the float scalar of the producer's type
    for (int depth = 0; depth < 2; ++depth)
      for (const Inst& in : code)
        if (in.words.size() > 2 && in.words[1] == scalar &&
            (in.opcode == uint32_t(Op::OpTypeVector) || in.opcode == uint32_t(Op::OpTypeMatrix)))
          scalar = in.words[2];
    EXPECT_EQ(c.words[1], scalar);
    // The disassembly: the original's lines, with the constant and the product added and every use of the
    // producer's result in the function bodies renamed.
    const uint32_t result = producer.words[2];
    const std::vector<std::string> mlines = lines(disassemble(*mutated));
    std::vector<std::string> expected;
    size_t uses = 0;
    for (size_t k = 0; k < original.size(); ++k) {
      if (k == functions) expected.push_back(normalized(mlines[functions]));  // the constant (checked above)
      const bool inBody = k >= functions && k != k0;
      const std::string line = inBody ? renamed(original[k], result, product) : normalized(original[k]);
      uses += inBody && line != normalized(original[k]);
      expected.push_back(line);
      if (k == k0)
        expected.push_back("%" + std::to_string(product) + " = " +
                           (want.multiply == Op::OpFMul               ? "OpFMul"
                            : want.multiply == Op::OpVectorTimesScalar ? "OpVectorTimesScalar"
                                                                       : "OpMatrixTimesScalar") +
                           " %" + std::to_string(producer.words[1]) + " %" + std::to_string(result) + " %" +
                           std::to_string(constant));
    }
    EXPECT_GE(uses, 1u) << what << " site " << site << ": the value is used";
    std::vector<std::string> got;
    for (const std::string& l : mlines) got.push_back(normalized(l));
    EXPECT_EQ(got, expected) << what << " site " << site;
    EXPECT_NO_THROW(validateSpirv(*mutated, op.id())) << what << " site " << site;
  }
  EXPECT_FALSE(apply(spirv, op, producers.size()));
}

using spv::BuiltIn;
// capturedHit's reads, in order: tMin, tMax, gl_HitTEXT (RayTmax again), world origin, world direction,
// object origin, object direction, object-to-world, world-to-object.
const std::vector<Producer> kCapturedHit = {
    load(BuiltIn::RayTminKHR, Op::OpFMul),
    load(BuiltIn::RayTmaxKHR, Op::OpFMul),
    load(BuiltIn::RayTmaxKHR, Op::OpFMul),
    load(BuiltIn::WorldRayOriginKHR, Op::OpVectorTimesScalar),
    load(BuiltIn::WorldRayDirectionKHR, Op::OpVectorTimesScalar),
    load(BuiltIn::ObjectRayOriginKHR, Op::OpVectorTimesScalar),
    load(BuiltIn::ObjectRayDirectionKHR, Op::OpVectorTimesScalar),
    load(BuiltIn::ObjectToWorldKHR, Op::OpMatrixTimesScalar),
    load(BuiltIn::WorldToObjectKHR, Op::OpMatrixTimesScalar),
};

// float.ulp on the capture pipeline's built-ins (the smoke tier's modules): every float built-in load.
TEST(Mutator, FloatUlpScalesEveryFloatBuiltInLoad) {
  for (const char* id : {"float.ulp:4ulp", "float.ulp:rel1e-3"}) {
    const Operator op = find(id);
    for (const char* f : {"capture_triangle.rchit", "capture_sphere.rchit"})
      checkFloatSites(compileFile(f, VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR), op, kCapturedHit, f);
    checkFloatSites(compileFile("capture.rmiss", VK_SHADER_STAGE_MISS_BIT_KHR), op,
                    {load(BuiltIn::RayTminKHR, Op::OpFMul), load(BuiltIn::RayTmaxKHR, Op::OpFMul),
                     load(BuiltIn::WorldRayOriginKHR, Op::OpVectorTimesScalar),
                     load(BuiltIn::WorldRayDirectionKHR, Op::OpVectorTimesScalar)},
                    "capture.rmiss");
    // Object origin and direction, then t-min and t-max twice (the entry root's test, then the exit root's).
    checkFloatSites(compileFile("intersection_sphere.rint", VK_SHADER_STAGE_INTERSECTION_BIT_KHR), op,
                    {load(BuiltIn::ObjectRayOriginKHR, Op::OpVectorTimesScalar),
                     load(BuiltIn::ObjectRayDirectionKHR, Op::OpVectorTimesScalar), load(BuiltIn::RayTminKHR, Op::OpFMul),
                     load(BuiltIn::RayTmaxKHR, Op::OpFMul), load(BuiltIn::RayTminKHR, Op::OpFMul),
                     load(BuiltIn::RayTmaxKHR, Op::OpFMul)},
                    "intersection_sphere.rint");
    EXPECT_EQ(countSites(compileFile("capture.rgen", VK_SHADER_STAGE_RAYGEN_BIT_KHR), op), 0u);
  }
}

// float.ulp on the hit-object float getters, both dialects, and on a closest-hit that has both getters
// (its probe) and built-in loads (its capture of an execution).
TEST(Mutator, FloatUlpScalesEveryFloatGetter) {
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) {
    const bool ext = d == Dialect::Ext;
    const std::vector<Producer> getters = {
        {ext ? Op::OpHitObjectGetRayTMinEXT : Op::OpHitObjectGetRayTMinNV, Op::OpFMul},
        {ext ? Op::OpHitObjectGetRayTMaxEXT : Op::OpHitObjectGetRayTMaxNV, Op::OpFMul},
        {ext ? Op::OpHitObjectGetWorldRayOriginEXT : Op::OpHitObjectGetWorldRayOriginNV, Op::OpVectorTimesScalar},
        {ext ? Op::OpHitObjectGetWorldRayDirectionEXT : Op::OpHitObjectGetWorldRayDirectionNV, Op::OpVectorTimesScalar},
        {ext ? Op::OpHitObjectGetObjectRayOriginEXT : Op::OpHitObjectGetObjectRayOriginNV, Op::OpVectorTimesScalar},
        {ext ? Op::OpHitObjectGetObjectRayDirectionEXT : Op::OpHitObjectGetObjectRayDirectionNV, Op::OpVectorTimesScalar},
        {ext ? Op::OpHitObjectGetObjectToWorldEXT : Op::OpHitObjectGetObjectToWorldNV, Op::OpMatrixTimesScalar},
        {ext ? Op::OpHitObjectGetWorldToObjectEXT : Op::OpHitObjectGetWorldToObjectNV, Op::OpMatrixTimesScalar},
    };
    for (const char* id : {"float.ulp:4ulp", "float.ulp:rel1e-3"}) {
      const Operator op = find(id);
      checkFloatSites(compileProbe({d, Construct::Trace, Stage::Raygen}), op, getters,
                      std::string(dialectName(d)) + " probe raygen");
      // The closest-hit probe: recordGetters comes before main's capturedHit in the module.
      std::vector<Producer> both = getters;
      both.insert(both.end(), kCapturedHit.begin(), kCapturedHit.end());
      checkFloatSites(compileProbe({d, Construct::Trace, Stage::ClosestHit}, 2), op, both,
                      std::string(dialectName(d)) + " probe closest-hit");
    }
  }
}

// Equivalence rules name sites by function and value: the probe's float getters sit in recordGetters, in
// the order the template reads them; the hint's getters in hintFor; a built-in decoration change in no function.
TEST(Mutator, DescribeSiteNamesTheFunctionAndTheValue) {
  const Words rgen = compileProbe({Dialect::Nv, Construct::Trace, Stage::Raygen, ProbeReorder::ThreadHint});
  const Operator ulp = find("float.ulp:4ulp");
  ASSERT_GE(countSites(rgen, ulp), 8u);
  const SiteInfo first = describeSite(rgen, ulp, 0);
  EXPECT_EQ(first.function, "recordGetters");
  EXPECT_EQ(first.what, "GetRayTMinNV");
  EXPECT_EQ(describeSite(rgen, ulp, 7).what, "GetWorldToObjectNV");
  const Operator index = find("getter.index:GetInstanceIdNV->GetPrimitiveIndexNV");
  std::set<std::string> functions;
  for (size_t k = 0; k < countSites(rgen, index); ++k) functions.insert(describeSite(rgen, index, k).function);
  EXPECT_EQ(functions, (std::set<std::string>{"recordGetters", "hintFor"}));
  // A built-in read redirected inside the capture closest-hit's main: a function, no float value.
  const Words chit = compileFile("capture_triangle.rchit", VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR);
  const SiteInfo load = describeSite(chit, find("builtin.index:InstanceId->PrimitiveId"), 0);
  EXPECT_FALSE(load.function.empty());
  EXPECT_TRUE(load.what.empty());
  EXPECT_EQ(describeSite(chit, ulp, 1000).function, "");  // no such site
}

// The NV run's rules (nv_equivalents.txt) on real modules, named as the suite names them: each rule covers
// its class and nothing beside it.
class NvRules : public testing::Test {
 protected:
  // Every mutant of operator `id` in shader `index` of the probe `key`, described as ser-mutate does.
  std::vector<Mutant> mutants(const ProbeKey& key, size_t index, const std::string& id) {
    return mutants(probeShaders(key)[index], id);
  }
  std::vector<Mutant> mutants(const ShaderModule& shader, const std::string& id) {
    const Words spirv = compileGlsl(instantiateFile(shader.file, shader.subs), shader.stage, shader.file);
    ops_.push_back(find(id));
    std::vector<Mutant> out;
    for (size_t site = 0; site < countSites(spirv, ops_.back()); ++site) {
      Mutant m{moduleName(shader.file, shader.subs), &ops_.back(), site};
      const SiteInfo info = describeSite(spirv, ops_.back(), site);
      m.function = info.function;
      m.what = info.what;
      out.push_back(m);
    }
    return out;
  }
  // The sites of `id` the rules cover, and those they do not.
  std::pair<std::set<size_t>, std::set<size_t>> split(const ProbeKey& key, size_t index, const std::string& id) {
    return split(probeShaders(key)[index], id);
  }
  std::pair<std::set<size_t>, std::set<size_t>> split(const ShaderModule& shader, const std::string& id) {
    std::set<size_t> covered, not_covered;
    for (const Mutant& m : mutants(shader, id)) (rules_.why(m) ? covered : not_covered).insert(m.site);
    return {covered, not_covered};
  }
  const Equivalents rules_{SER_NV_EQUIVALENTS};
  std::deque<Operator> ops_;  // a deque does not move its elements: Mutant points at its operator
};

TEST_F(NvRules, HintGettersAndToleranced4UlpOnly) {
  const ProbeKey hinted{Dialect::Nv, Construct::Trace, Stage::Raygen, ProbeReorder::ThreadHint};
  // GetInstanceId: once where the probe records it, once in hintFor.
  const auto [hint, recorded] = split(hinted, 0, "getter.index:GetInstanceIdNV->GetPrimitiveIndexNV");
  EXPECT_EQ(hint.size(), 1u);
  EXPECT_EQ(recorded.size(), 1u);
  for (const Mutant& m : mutants(hinted, 0, "float.ulp:4ulp"))
    EXPECT_EQ(rules_.why(m) != nullptr, m.what.find("Object") != std::string::npos) << m.key();
  for (const Mutant& m : mutants(hinted, 0, "float.ulp:rel1e-3")) EXPECT_EQ(rules_.why(m), nullptr) << m.key();
}

TEST_F(NvRules, EmptyObjectsExecuteNothingAndAreNeitherHitNorMiss) {
  const ProbeKey empty{Dialect::Nv, Construct::RecordEmpty, Stage::Raygen};
  EXPECT_TRUE(split(empty, 0, "execute.repeat:ExecuteShaderNV").second.empty());
  EXPECT_TRUE(split(empty, 0, "getter.hit_miss:IsHitNV->IsMissNV").second.empty());
  EXPECT_FALSE(split(empty, 0, "getter.hit_miss:IsHitNV->IsMissNV").first.empty());
  // Record-hit in the miss stage makes only empty objects too; a traced object is no empty one.
  EXPECT_TRUE(split({Dialect::Nv, Construct::RecordHit, Stage::Miss}, 1, "execute.skip:ExecuteShaderNV").second.empty());
  EXPECT_TRUE(split({Dialect::Nv, Construct::Trace, Stage::Raygen}, 0, "execute.repeat:ExecuteShaderNV").first.empty());
  // The other-payload probe's key is long; it must still be named, not hashed, for the rules to see it.
  const ProbeKey other{Dialect::Nv, Construct::RecordHitWithIndex, Stage::Raygen, ProbeReorder::None, true};
  EXPECT_NE(moduleName(probeShaders(other)[0].file, probeShaders(other)[0].subs)
                .find("PROBE_KEY=nv.record_hit_with_index.raygen.other_payload"),
            std::string::npos);
}

TEST_F(NvRules, TracedObjectsInTheMissStageCoverOnlyHitReads) {
  const ProbeKey miss{Dialect::Nv, Construct::Trace, Stage::Miss};
  const size_t rmiss = 1;
  EXPECT_TRUE(split(miss, rmiss, "getter.index:GetInstanceIdNV->GetPrimitiveIndexNV").second.empty());
  // IsHit: the state word (site 0) is checked; "hit or miss" (1) and the hit block (2) are covered.
  EXPECT_EQ(split(miss, rmiss, "getter.hit_miss:IsHitNV->IsMissNV").first, (std::set<size_t>{1, 2}));
  EXPECT_EQ(split(miss, rmiss, "getter.hit_miss:IsMissNV->IsHitNV").first, std::set<size_t>{});
  EXPECT_FALSE(split(miss, rmiss, "getter.origin:GetObjectRayOriginNV->GetWorldRayOriginNV").first.empty());
  // The world ray read as the object ray: covered only where every object is a miss ("either": the object
  // ray of a miss is undefined, NVIDIA's is the world ray), not where hits are probed too.
  EXPECT_TRUE(split(miss, rmiss, "getter.origin:GetWorldRayOriginNV->GetObjectRayOriginNV").second.empty());
  EXPECT_TRUE(split({Dialect::Nv, Construct::Trace, Stage::Raygen}, 0,
                    "getter.origin:GetWorldRayOriginNV->GetObjectRayOriginNV").first.empty());
  EXPECT_FALSE(split({Dialect::Nv, Construct::RecordMiss, Stage::Raygen}, 0,
                     "getter.direction:GetWorldRayDirectionNV->GetObjectRayDirectionNV").first.empty());
  for (const Mutant& m : mutants(miss, rmiss, "float.ulp:rel1e-3"))
    EXPECT_EQ(rules_.why(m) != nullptr, m.what.find("Object") != std::string::npos) << m.key();
  // The same module of the ray generation stage is not covered.
  EXPECT_TRUE(split({Dialect::Nv, Construct::Trace, Stage::Raygen}, rmiss,
                    "getter.index:GetInstanceIdNV->GetPrimitiveIndexNV").first.empty());
}

TEST_F(NvRules, TracedObjectsInTheClosestHitStageCoverOnlyTheMissHalf) {
  const ProbeKey hit{Dialect::Nv, Construct::Trace, Stage::ClosestHit};
  const size_t rmiss = 1, triangleChit = 2;
  EXPECT_EQ(split(hit, triangleChit, "getter.hit_miss:IsMissNV->IsHitNV").first, std::set<size_t>{1});
  EXPECT_TRUE(split(hit, triangleChit, "getter.hit_miss:IsHitNV->IsMissNV").first.empty());
  // Its miss shader's capture code, and the 4ulp of a hit's tMax (= t, toleranced), but not of tMin.
  EXPECT_TRUE(split(hit, rmiss, "builtin.t_range:RayTmin->RayTmax").second.empty());
  for (const Mutant& m : mutants(hit, triangleChit, "float.ulp:4ulp"))
    if (m.function == "recordGetters") {
      EXPECT_EQ(rules_.why(m) != nullptr, m.what.find("Object") != std::string::npos || m.what == "GetRayTMaxNV") << m.key();
    }
  // In the miss stage, the closest-hit's capture code.
  EXPECT_TRUE(split({Dialect::Nv, Construct::Trace, Stage::Miss}, triangleChit, "builtin.index:InstanceId->PrimitiveId")
                  .second.empty());
  EXPECT_TRUE(split({Dialect::Nv, Construct::Trace, Stage::Raygen}, triangleChit, "builtin.index:InstanceId->PrimitiveId")
                  .first.empty());
}

// hit_object_array: object 2 is empty and objects 1 and 4 are misses, in every indexing form; what the other
// objects read, and object 2's state word, stay faults.
TEST_F(NvRules, HitObjectArrayCoversOnlyReadsOfKindsTheObjectIsNot) {
  for (ArrayIndexing x : {ArrayIndexing::Constant, ArrayIndexing::Uniform, ArrayIndexing::NonUniform}) {
    const ShaderModule rgen = hitObjectArrayPipeline(Dialect::Ext, x).raygen;
    SCOPED_TRACE(arrayIndexingName(x));
    EXPECT_EQ(split(rgen, "execute.skip:ExecuteShaderEXT").first, std::set<size_t>{2});
    EXPECT_EQ(split(rgen, "getter.hit_miss:IsHitEXT->IsMissEXT").first, (std::set<size_t>{4, 5}));
    EXPECT_EQ(split(rgen, "getter.hit_miss:IsMissEXT->IsHitEXT").first, std::set<size_t>{2});
    EXPECT_EQ(split(rgen, "getter.index:GetPrimitiveIndexEXT->GetInstanceIdEXT").first, (std::set<size_t>{1, 2, 4}));
    EXPECT_EQ(split(rgen, "getter.t_range:GetRayTMaxEXT->GetRayTMinEXT").first, std::set<size_t>{2});
    EXPECT_EQ(split(rgen, "float.ulp:4ulp").first, std::set<size_t>{2});
  }
}

// Record-from-query runs on triangle scenes only: the sphere closest-hit's capture, and nothing else.
TEST_F(NvRules, FromQueryCoversOnlyTheSphereClosestHit) {
  const ProbeKey query{Dialect::Ext, Construct::FromQuery, Stage::Raygen};
  const size_t sphereChit = 3, triangleChit = 2;
  EXPECT_TRUE(split(query, sphereChit, "builtin.index:InstanceId->PrimitiveId").second.empty());
  EXPECT_TRUE(split(query, triangleChit, "builtin.index:InstanceId->PrimitiveId").first.empty());
  EXPECT_TRUE(split({Dialect::Ext, Construct::Trace, Stage::Raygen}, sphereChit, "builtin.index:InstanceId->PrimitiveId")
                  .first.empty());
  // Its tMax is a hit's t: the 4-ULP change only, and only of GetRayTMax.
  for (const Mutant& m : mutants(query, 0, "float.ulp:4ulp"))
    if (m.function == "recordGetters") {
      EXPECT_EQ(rules_.why(m) != nullptr, m.what == "GetRayTMaxEXT" || m.what.find("Object") != std::string::npos) << m.key();
    }
  for (const Mutant& m : mutants(query, 0, "float.ulp:rel1e-3"))
    if (m.what == "GetRayTMaxEXT") {
      EXPECT_EQ(rules_.why(m), nullptr) << m.key();
    }
}

// EXT set_sbt_record_index (a trace, then the index set on hits): the trace's rules, and the set itself only
// in the miss stage, where no hit is traced.
TEST_F(NvRules, SetIndexObjectsFollowTheTracesRules) {
  const ProbeKey miss{Dialect::Ext, Construct::TraceSetSbtIndex, Stage::Miss};
  const size_t rmiss = 1, triangleChit = 2;
  EXPECT_TRUE(split(miss, rmiss, "getter.index:GetInstanceIdEXT->GetPrimitiveIndexEXT").second.empty());
  EXPECT_EQ(split(miss, rmiss, "getter.hit_miss:IsHitEXT->IsMissEXT").first, (std::set<size_t>{1, 2}));
  EXPECT_EQ(split(miss, rmiss, "getter.hit_miss:IsMissEXT->IsHitEXT").first, std::set<size_t>{});
  EXPECT_TRUE(split(miss, rmiss, "drop.set_sbt_index:SetShaderBindingTableRecordIndexEXT").second.empty());
  EXPECT_TRUE(split(miss, triangleChit, "builtin.index:InstanceId->PrimitiveId").second.empty());
  // Ray generation and closest-hit probes set the index on hits: dropping it is a fault there.
  for (Stage stage : {Stage::Raygen, Stage::ClosestHit}) {
    const ProbeKey key{Dialect::Ext, Construct::TraceSetSbtIndex, stage};
    const size_t probe = stage == Stage::Raygen ? 0 : triangleChit;
    EXPECT_TRUE(split(key, probe, "drop.set_sbt_index:SetShaderBindingTableRecordIndexEXT").first.empty()) << stageName(stage);
    EXPECT_TRUE(split(key, probe, "getter.index:GetInstanceIdEXT->GetPrimitiveIndexEXT").first.empty()) << stageName(stage);
  }
  const ProbeKey hit{Dialect::Ext, Construct::TraceSetSbtIndex, Stage::ClosestHit};
  EXPECT_EQ(split(hit, triangleChit, "getter.hit_miss:IsMissEXT->IsHitEXT").first, std::set<size_t>{1});
  EXPECT_TRUE(split(hit, rmiss, "builtin.t_range:RayTmin->RayTmax").second.empty());
}

}  // namespace
}  // namespace ser::mutation

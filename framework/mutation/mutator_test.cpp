// The operators on real modules of the suite: each applies where its built-in or getter is used, the
// mutant differs from the original in exactly one word and still passes spirv-val.
#include <glslang/SPIRV/spirv.hpp11>
#include <gtest/gtest.h>

#include "framework/mutation/mutator.h"
#include "framework/ser/probe.h"
#include "framework/shader/compiler.h"
#include "framework/shader/templates.h"

namespace ser::mutation {
namespace {

std::vector<uint32_t> compileFile(const std::string& file, VkShaderStageFlagBits stage, const Substitutions& subs = {}) {
  return compileGlsl(instantiateFile(file, subs), stage, file);
}

size_t differingWords(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// Every built-in operator applies to the capture closest-hit shader (it reads all of them).
TEST(Mutator, EveryBuiltinOperatorAppliesOnceToCaptureClosestHit) {
  const auto spirv = compileFile("capture_triangle.rchit", VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR);
  size_t builtinOps = 0;
  for (const Operator& op : allOperators()) {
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
    const ProbeShader s = probeShaders({d, Construct::Trace, Stage::Raygen})[0];
    const auto spirv = compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file);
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
  for (const Operator& op : allOperators()) EXPECT_EQ(countSites({1, 2, 3}, op), 0u);
}

}  // namespace
}  // namespace ser::mutation

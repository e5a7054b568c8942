// The word-level IR: parse + emit is the identity on real modules, and the grammar-driven id walk finds
// every id (a module whose ids are all renumbered through it still passes spirv-val, and one where a single
// id is missed would not).
#include <gtest/gtest.h>

#include <map>

#include <spirv-tools/libspirv.hpp>
#include <spirv/unified1/spirv.hpp11>

#include "framework/shader/compiler.h"
#include "framework/ser/probe.h"
#include "layer/spirv/grammar.h"
#include "layer/spirv/module.h"
#include "layer/tests/spirv_test_util.h"

namespace serlayer::spirv {
namespace {

TEST(SpirvIr, GrammarKnowsTheSerOpcodes) {
  EXPECT_EQ(opcodeName(uint32_t(spv::Op::OpHitObjectTraceRayEXT)), "OpHitObjectTraceRayEXT");
  EXPECT_EQ(opcodeName(uint32_t(spv::Op::OpReorderThreadWithHintNV)), "OpReorderThreadWithHintNV");
  EXPECT_TRUE(hasResultType(uint32_t(spv::Op::OpHitObjectGetRayTMaxEXT)));
  EXPECT_FALSE(hasResult(uint32_t(spv::Op::OpHitObjectTraceRayEXT)));
  EXPECT_TRUE(hasResult(uint32_t(spv::Op::OpTypeHitObjectEXT)));
}

TEST(SpirvIr, EnumParametersAreClassified) {
  // OpDecorate %5 BuiltIn LaunchIdKHR: target id, decoration enum, BuiltIn enum (not an id).
  std::vector<Role> roles;
  const std::vector<uint32_t> decorate = {5, uint32_t(spv::Decoration::BuiltIn), uint32_t(spv::BuiltIn::LaunchIdKHR)};
  walkOperands(uint32_t(spv::Op::OpDecorate), decorate, [&](size_t, Role r) { roles.push_back(r); });
  EXPECT_EQ(roles, (std::vector<Role>{Role::Id, Role::Enum, Role::Enum}));
  // OpLoad %t %r %p Volatile|Aligned 4: the alignment is a literal.
  roles.clear();
  const std::vector<uint32_t> load = {1, 2, 3, 3, 4};
  walkOperands(uint32_t(spv::Op::OpLoad), load, [&](size_t, Role r) { roles.push_back(r); });
  EXPECT_EQ(roles, (std::vector<Role>{Role::ResultType, Role::Result, Role::Id, Role::Enum, Role::Literal}));
  // OpImageSampleExplicitLod ... Lod|ConstOffset %lod %off: image-operand parameters are ids.
  roles.clear();
  const std::vector<uint32_t> sample = {1, 2, 3, 4, 0x2 | 0x8, 5, 6};
  walkOperands(uint32_t(spv::Op::OpImageSampleExplicitLod), sample, [&](size_t, Role r) { roles.push_back(r); });
  EXPECT_EQ(roles.back(), Role::Id);
  EXPECT_EQ(roles[4], Role::Enum);
  // OpEntryPoint: model enum, function id, name string, interface ids.
  roles.clear();
  std::vector<uint32_t> ep = {uint32_t(spv::ExecutionModel::RayGenerationKHR), 4};
  for (uint32_t w : encodeString("main")) ep.push_back(w);
  ep.push_back(9);
  walkOperands(uint32_t(spv::Op::OpEntryPoint), ep, [&](size_t, Role r) { roles.push_back(r); });
  EXPECT_EQ(roles, (std::vector<Role>{Role::Enum, Role::Id, Role::String, Role::String, Role::Id}));
}

class RoundTrip : public testing::TestWithParam<ser::ProbeKey> {};

TEST_P(RoundTrip, ParseEmitIsIdentityAndRenumberingValidates) {
  for (const auto& [stage, spirv] : testutil::compileProbe(GetParam())) {
    const Module m = Module::parse(spirv);
    EXPECT_EQ(m.emit(), spirv);

    // Renumber every id through the walk (reverse order, so every id changes): still valid.
    Module r = Module::parse(spirv);
    const uint32_t bound = r.bound;
    auto remap = [&](uint32_t& id) { id = bound - id; };
    r.forEach([&](Instruction& i) { i.forEachId(remap); });
    const auto renumbered = r.emit();
    EXPECT_NE(renumbered, spirv);
    EXPECT_EQ(testutil::validate(renumbered), "") << ser::ProbeKey(GetParam()).name();
  }
}

TEST(SpirvIr, ReplacingOneIdUseIsSeenBySpirvVal) {
  // Sanity for the test above: replace one id use (the first OpLoad's pointer) by an unrelated id and
  // spirv-val must reject it, so the renumbering test does prove every id is found.
  auto modules = testutil::compileProbe({ser::Dialect::Ext, ser::Construct::Trace, ser::Stage::Raygen});
  Module m = Module::parse(modules[0].second);
  bool done = false;
  for (Function& f : m.functions)
    for (Block& b : f.blocks)
      for (Instruction& i : b.body)
        if (!done && i.opcode == uint32_t(spv::Op::OpLoad)) i.ops[2] = i.ops[0], done = true;
  ASSERT_TRUE(done);
  EXPECT_NE(testutil::validate(m.emit()), "");
}

INSTANTIATE_TEST_SUITE_P(Probes, RoundTrip, testing::ValuesIn(ser::allProbeKeys()), testutil::keyName);

}  // namespace
}  // namespace serlayer::spirv

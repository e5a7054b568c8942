// Every SER module of the suite, lowered as the pipeline it belongs to, passes spirv-val and holds no SER
// capability, extension or opcode afterwards.
#include <gtest/gtest.h>

#include <spirv/unified1/spirv.hpp11>

#include "framework/ser/reorder.h"
#include "layer/lower/lower.h"
#include "layer/spirv/module.h"
#include "layer/tests/spirv_test_util.h"

namespace serlayer {
namespace {

const LoweringOptions kOptions{248, false};

std::vector<StageIn> stagesOf(const std::vector<testutil::StageModule>& modules) {
  std::vector<StageIn> in;
  for (const auto& [stage, spirv] : modules) in.push_back({stage, spirv, "main"});
  return in;
}

// "" when clean, else what SER remains.
std::string serLeftovers(const std::vector<uint32_t>& words) {
  const spirv::Module m = spirv::Module::parse(words);
  std::string left;
  for (const auto& c : m.capabilities)
    if (c.ops[0] == uint32_t(spv::Capability::ShaderInvocationReorderEXT) ||
        c.ops[0] == uint32_t(spv::Capability::ShaderInvocationReorderNV))
      left += "capability ";
  for (const auto& e : m.extensions)
    if (spirv::decodeString(e.ops, 0).find("invocation_reorder") != std::string::npos) left += "extension ";
  m.forEach([&](const spirv::Instruction& i) {
    if (i.name().find("HitObject") != std::string::npos || i.name().find("ReorderThread") != std::string::npos)
      left += i.name() + " ";
    if (i.opcode == uint32_t(spv::Op::OpVariable) && (i.ops[2] == uint32_t(spv::StorageClass::HitObjectAttributeEXT) ||
                                                      i.ops[2] == uint32_t(spv::StorageClass::HitObjectAttributeNV)))
      left += "attribute-variable ";
  });
  return left;
}

void expectLowersCleanly(const std::vector<testutil::StageModule>& modules, const std::string& name) {
  PipelineLowering out;
  ASSERT_NO_THROW(out = lowerPipeline(stagesOf(modules), kOptions)) << name;
  ASSERT_TRUE(out.usesSer) << name;
  ASSERT_EQ(out.stages.size(), modules.size());
  for (size_t i = 0; i < modules.size(); ++i) {
    const std::string errors = testutil::validate(out.stages[i]);
    EXPECT_EQ(errors, "") << name << " stage " << modules[i].first << "\n" << testutil::disassemble(out.stages[i]);
    EXPECT_EQ(serLeftovers(out.stages[i]), "") << name << " stage " << modules[i].first;
  }
}

class LowerProbe : public testing::TestWithParam<ser::ProbeKey> {};

TEST_P(LowerProbe, EveryStageValidatesWithoutSer) {
  expectLowersCleanly(testutil::compileProbe(GetParam()), GetParam().name());
}

INSTANTIATE_TEST_SUITE_P(Probes, LowerProbe, testing::ValuesIn(testutil::probeKeys()), testutil::keyName);

TEST(LowerReorder, EveryShapeInBothDialectsValidatesWithoutSer) {
  using namespace ser;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (ReorderShape shape : {ReorderShape::Hint, ReorderShape::Loop, ReorderShape::Divergent, ReorderShape::Repeated})
      for (bool wide : {false, true}) {
        const ReorderKey key{d, shape, wide};
        expectLowersCleanly(testutil::compileShaders({reorderShader(key)}), key.name());
      }
}

}  // namespace
}  // namespace serlayer

// Every module of every SER probe pipeline, in both dialects, compiles with glslang and passes spirv-val,
// whether or not any available driver can run it.
#include <gtest/gtest.h>

#include "framework/shader/compiler.h"
#include "framework/ser/probe.h"
#include "framework/ser/reorder.h"

namespace ser {
namespace {

class ProbeCompile : public testing::TestWithParam<ProbeKey> {};

TEST_P(ProbeCompile, EveryModuleCompilesAndValidates) {
  for (const ProbeShader& s : probeShaders(GetParam()))
    EXPECT_NO_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file)) << s.file;
}

INSTANTIATE_TEST_SUITE_P(AllProbes, ProbeCompile, testing::ValuesIn(allProbeKeys()),
                         [](const testing::TestParamInfo<ProbeKey>& info) {
                           std::string n = info.param.name();
                           for (char& ch : n) if (ch == '.') ch = '_';
                           return n;
                         });

TEST(ReorderCompile, EveryShapeInBothDialectsCompilesAndValidates) {
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (ReorderShape shape : {ReorderShape::Hint, ReorderShape::Loop, ReorderShape::Divergent, ReorderShape::Repeated})
      for (bool wide : {false, true}) {
        const ProbeShader s = reorderShader({d, shape, wide});
        EXPECT_NO_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file))
            << ReorderKey{d, shape, wide}.name();
      }
}

TEST(ReorderMirror, MatchesHandComputedWords) {
  // pcg(0 * 64 + 2) computed by hand from the shader's constants:
  // s = 2 * 747796405 + 2891336453 = 4386929263, mod 2^32 = 91961967; the rest follows the same steps.
  auto pcg = [](uint32_t v) {
    const uint32_t s = v * 747796405u + 2891336453u;
    const uint32_t w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
  };
  EXPECT_EQ(2u * 747796405u + 2891336453u, 91961967u);
  EXPECT_EQ(expectedStateWord(0, 2, 256), pcg(2));
  EXPECT_EQ(expectedStateWord(5, 33, 256), 5u);   // launch id
  EXPECT_EQ(expectedStateWord(5, 34, 256), 256u); // launch size
  EXPECT_EQ(expectedStateWord(1, 3, 256) & 0x7F800000u, 0x3F000000u);  // floats in [0.5, 1) magnitude
  EXPECT_EQ(expectedReorders(ReorderShape::Loop, 4), 2u);
  EXPECT_EQ(expectedReorders(ReorderShape::Divergent, 3), 0u);
}

// A template that uses a function the dialect lacks must fail to compile, not silently test something else.
TEST(ProbeCompile, FusedFormsDoNotExistInNv) {
  ProbeKey key{Dialect::Nv, Construct::Trace, Stage::Raygen, ProbeReorder::ReorderExecute};
  const ProbeShader s = probeShaders(key)[0];
  EXPECT_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file), ShaderError);
}

TEST(ProbeCompile, RecordHitDoesNotExistInExt) {
  ProbeKey key{Dialect::Ext, Construct::RecordHit, Stage::Raygen};
  const ProbeShader s = probeShaders(key)[0];
  EXPECT_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file), ShaderError);
}

}  // namespace
}  // namespace ser

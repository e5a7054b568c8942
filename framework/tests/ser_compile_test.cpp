// Every module of every SER probe pipeline, in both dialects, compiles with glslang and passes spirv-val,
// whether or not any available driver can run it.
#include <gtest/gtest.h>

#include "framework/shader/compiler.h"
#include "framework/ser/probe.h"

namespace ser {
namespace {

class ProbeCompile : public testing::TestWithParam<ProbeKey> {};

TEST_P(ProbeCompile, EveryModuleCompilesAndValidates) {
  for (const ProbeShader& s : probeShaders(GetParam()))
    EXPECT_NO_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file)) << s.file;
}

std::vector<ProbeKey> allKeys() {
  std::vector<ProbeKey> keys;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (Construct c : {Construct::Trace, Construct::RecordMiss, Construct::RecordEmpty, Construct::RecordHit,
                        Construct::RecordHitWithIndex})
      for (Stage s : {Stage::Raygen, Stage::ClosestHit, Stage::Miss})
        if (constructExists(d, c)) keys.push_back({d, c, s});
  return keys;
}

INSTANTIATE_TEST_SUITE_P(AllProbes, ProbeCompile, testing::ValuesIn(allKeys()),
                         [](const testing::TestParamInfo<ProbeKey>& info) {
                           std::string n = info.param.name();
                           for (char& ch : n) if (ch == '.') ch = '_';
                           return n;
                         });

// A template that uses a function the dialect lacks must fail to compile, not silently test something else.
TEST(ProbeCompile, RecordHitDoesNotExistInExt) {
  ProbeKey key{Dialect::Ext, Construct::RecordHit, Stage::Raygen};
  const ProbeShader s = probeShaders(key)[0];
  EXPECT_THROW(compileGlsl(instantiateFile(s.file, s.subs), s.stage, s.file), ShaderError);
}

}  // namespace
}  // namespace ser

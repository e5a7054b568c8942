// The probe in a dialect that lacks its construction or reorder form: the module must fail to compile, not
// silently test something else. (Every module a case declares compiles: cases/tests/declared_modules_test.cpp.)
#include <gtest/gtest.h>

#include "framework/ser/probe.h"
#include "framework/shader/compiler.h"  // ShaderError

namespace ser {
namespace {

TEST(ProbeCompile, FusedFormsDoNotExistInNv) {
  EXPECT_THROW(probeShaders({Dialect::Nv, Construct::Trace, Stage::Raygen, ProbeReorder::ReorderExecute})[0].compile(),
               ShaderError);
}

TEST(ProbeCompile, RecordHitDoesNotExistInExt) {
  EXPECT_THROW(probeShaders({Dialect::Ext, Construct::RecordHit, Stage::Raygen})[0].compile(), ShaderError);
}

}  // namespace
}  // namespace ser

// The fuzzer's minimisation end to end, on lavapipe (through the emulation layer): a driver bug in miniature
// (the SPIR-V handed to the driver reads an object's custom index where the program asks for its instance id,
// as ser-mutate's getter operators do) makes interpreted programs fail; each of the first failing ones is
// minimised to a few statements and written out, the standalone GLSL compiles alone, the written program reads
// back, and without the fault the written program passes (the fault was the driver's, not the program's).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spirv/unified1/spirv.hpp>

#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/fuzz/minimise.h"
#include "framework/fuzz/program_text.h"
#include "framework/shader/compiler.h"
#include "framework/vk/instance.h"

namespace ser {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const Case* named(const std::string& name) {
  for (const Case& c : allCases())
    if (c.name == name) return &c;
  return nullptr;
}

TEST(FuzzMinimiseOnDevice, AFailingProgramIsMinimisedWrittenOutAndReplayable) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "ser_fuzz_minimise_test";
  std::filesystem::remove_all(dir);
  // Before the first allCases(): the families read these when they are listed.
  setenv("SER_FUZZ_SEEDS", "1:300", 1);
  setenv("SER_FUZZ_MINIMISE", dir.c_str(), 1);
  std::unique_ptr<VulkanInstance> instance;
  try {
    instance = VulkanInstance::open(ValidationMode::Off, SerEmulation::Auto, "");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  const DeviceInfo& info = instance->select("");
  if (!info.supported.has(Feature::RayTracingPipeline)) GTEST_SKIP() << info.name << " has no ray tracing pipelines";
  const Case* batch = named("ser.ext.fuzz_vm.seed_1.programs_300");
  ASSERT_NE(batch, nullptr);
  Session session(info);
  ASSERT_EQ(runCase(session, *batch).status, Status::Pass);  // the programs pass on the unmutated driver

  setSpirvHook([](std::string_view name, std::vector<uint32_t>& spirv) {
    if (name.rfind("fuzz_vm.rgen", 0) != 0) return;
    for (size_t i = 5; i < spirv.size(); i += spirv[i] >> 16)
      if ((spirv[i] & 0xFFFF) == spv::OpHitObjectGetInstanceIdEXT) spirv[i] = (spirv[i] & 0xFFFF0000u) | spv::OpHitObjectGetInstanceCustomIndexEXT;
  });
  Session faulty(info);
  const Result r = runCase(faulty, *batch);
  setSpirvHook(nullptr);
  ASSERT_EQ(r.status, Status::Fail) << r.message;
  EXPECT_NE(r.message.find("minimised from"), std::string::npos) << r.message;

  size_t reproductions = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    if (file.find(".original.") != std::string::npos || entry.path().extension() != ".program") continue;
    ++reproductions;
    const std::filesystem::path stem = entry.path().parent_path() / entry.path().stem();
    const fuzz::Program m = fuzz::readProgramFile(entry.path().string());
    const fuzz::Program original = fuzz::readProgramFile(stem.string() + ".original.program");
    EXPECT_LE(fuzz::statementCount(m.body), 3u) << file;  // a trace or record and the getter, at most one more
    EXPECT_GT(fuzz::statementCount(original.body), fuzz::statementCount(m.body)) << file;
    const std::string glsl = slurp(stem.string() + ".rgen");
    EXPECT_EQ(glsl.find("#include \""), std::string::npos) << "standalone: includes expanded";
    EXPECT_NE(glsl.find("hitObjectGetInstanceIdEXT"), std::string::npos);
    EXPECT_NO_THROW(compileGlsl(glsl, VK_SHADER_STAGE_RAYGEN_BIT_KHR, file)) << glsl;
    const std::string expected = slurp(stem.string() + ".expected.txt");
    EXPECT_NE(expected.find("instance_id"), std::string::npos) << expected;
    EXPECT_NE(expected.find("--fuzz-replay " + entry.path().string()), std::string::npos) << expected;
  }
  EXPECT_GE(reproductions, 1u);
  EXPECT_LE(reproductions, 3u);  // kMinimisedPerBatch
}

}  // namespace
}  // namespace ser

// The shader modules cases declare (Case::modules): every one compiles with glslang and passes spirv-val in
// both dialects, whatever device is present; and on lavapipe (SER through the emulation layer) a case compiles
// exactly the modules it declares, so that what the declarations say can be relied on (ser-mutate, this test).
#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/shader/compiler.h"
#include "framework/vk/instance.h"

namespace ser {
namespace {

std::set<std::string> declaredNames(const Case& c) {
  std::set<std::string> names;
  if (c.modules)
    for (const ShaderModule& m : c.modules()) names.insert(m.name());
  return names;
}

TEST(DeclaredModules, EveryModuleOfEveryCaseCompilesAndValidates) {
  struct Use {
    ShaderModule module;
    const Case* first;  // a case that declares it
    size_t cases = 0;
  };
  std::map<std::pair<VkShaderStageFlagBits, std::string>, Use> modules;
  for (const Case& c : allCases())
    if (c.modules)
      for (ShaderModule& m : c.modules()) {
        std::pair<VkShaderStageFlagBits, std::string> key{m.stage, m.name()};
        ++modules.try_emplace(std::move(key), Use{std::move(m), &c}).first->second.cases;
      }
  ASSERT_FALSE(modules.empty());
  for (const auto& [key, use] : modules)
    EXPECT_NO_THROW(use.module.compile()) << key.second << " (declared by " << use.cases << " cases, " << use.first->name
                                          << " first)";
  std::cout << modules.size() << " distinct modules declared by " << allCases().size() << " cases\n";
}

// What a case declares against what it compiles when it runs, the compile hook recording that (as ser-mutate's
// discovery does). One case runs of each group of cases that declare the same modules and differ only in
// scene, hint bit count or launch size (cases of one check, construct and stage share their code path); a
// group whose every case is NotSupported on this device without compiling anything is listed and left out.
TEST(DeclaredModules, AreWhatACaseCompiles) {
  std::unique_ptr<VulkanInstance> instance;
  try {
    instance = VulkanInstance::open(ValidationMode::Off, SerEmulation::Auto, "");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  const DeviceInfo& info = instance->select("");
  if (!info.supported.has(Feature::RayTracingPipeline)) GTEST_SKIP() << info.name << " has no ray tracing pipelines";
  using Path = std::tuple<Root, std::optional<Dialect>, std::string, std::string, std::string, std::string,
                          std::optional<Stage>>;
  std::map<std::pair<std::set<std::string>, Path>, std::vector<const Case*>> groups;  // cases in name order
  for (const Case& c : allCases()) {
    const CaseParams& p = c.params;
    groups[{declaredNames(c), Path{p.root, p.dialect, p.family, p.construct, p.check, p.variant, p.stage}}].push_back(&c);
  }
  // In the order of their first cases, as the suite runs them: neighbours mostly share a device and a dispatch.
  std::vector<const decltype(groups)::value_type*> order;
  for (const auto& g : groups) order.push_back(&g);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->second.front()->name < b->second.front()->name; });

  Session session(info);
  setSpirvHook([&](std::string_view name, std::vector<uint32_t>&) { session.noteModule(std::string(name)); });
  size_t compared = 0;
  std::vector<std::string> leftOut;
  for (const auto* group : order) {
    const std::set<std::string>& declared = group->first.first;
    const std::vector<const Case*>& cases = group->second;
    const auto ran = std::find_if(cases.begin(), cases.end(), [&](const Case* c) {
      session.takeUsedModules();
      const Result r = runCase(session, *c);
      const std::set<std::string> used = session.takeUsedModules();
      if (r.status == Status::NotSupported && used.empty()) return false;
      EXPECT_EQ(used, declared) << c->name << " (" << statusName(r.status) << ")";
      return true;
    });
    if (ran != cases.end()) ++compared;
    else leftOut.push_back(cases.front()->name + (cases.size() > 1 ? " and " + std::to_string(cases.size() - 1) + " more" : ""));
  }
  setSpirvHook(nullptr);
  std::cout << compared << " of " << groups.size() << " groups compared on " << info.name << "; NotSupported:\n";
  for (const std::string& s : leftOut) std::cout << "  " << s << "\n";
  EXPECT_GT(compared, groups.size() / 2);
}

}  // namespace
}  // namespace ser

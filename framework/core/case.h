// A case is a value: typed parameters (case_params.h) from which its stable dotted name and its tier are
// derived, the device features it needs (checked before anything is allocated: missing ones make it
// NotSupported, never Fail), the shader modules it compiles (declared up front, as VK-GL-CTS's initPrograms
// does) and the function that runs and judges it. Families are functions returning cases; the GoogleTest
// adapter (runner/) is a thin layer on top.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "framework/core/case_params.h"
#include "framework/core/status.h"
#include "framework/core/tier.h"
#include "framework/shader/module.h"
#include "framework/vk/features.h"

namespace ser {

class Session;
struct DeviceInfo;

struct Case {
  // Further support conditions (limits, properties); returns the NotSupported reason, or nothing.
  using Support = std::function<std::optional<std::string>(const DeviceInfo&)>;
  // Every module the case's pipelines compile; empty (or no function) for a case without shaders.
  using Modules = std::function<std::vector<ShaderModule>()>;
  using Run = std::function<Result(Session&)>;

  // Throws std::logic_error for malformed parameters (caseName).
  Case(CaseParams params, FeatureSet features, Support supported, Modules modules, Run run);
  // For a wrapper of a registered case (the runner's fault injection). A family's case made this way, its name
  // set by hand, is refused when it registers (checkDerived).
  Case() = default;

  CaseParams params;
  std::string name;  // caseName(params): ser.ext.trace.hit_kind.raygen.multi_instance
  Tier tier = Tier::Smoke;  // tierOf(params)
  FeatureSet features;
  Support supported;
  Modules modules;
  Run run;
};

using Family = std::vector<Case> (*)();

// Families register themselves from their own file: SER_FAMILY(myFamily);
bool registerFamily(const char* name, Family family);
// Throws std::logic_error unless the case's name and tier are its parameters'.
void checkDerived(const Case& c);
// Every case of every family, sorted by name (stable across runs and builds). Throws std::logic_error on a
// duplicate name, malformed parameters or a case that fails checkDerived.
const std::vector<Case>& allCases();

}  // namespace ser

#define SER_FAMILY(fn) [[maybe_unused]] static const bool ser_family_registered_##fn = ::ser::registerFamily(#fn, fn)

// Test-only faults, so that CI can prove the isolating runner survives what real drivers do:
//   SER_FAULT_INJECT="PATTERN=KIND,PATTERN=KIND,..."   (PATTERN: a case name pattern, '*' and '?')
// KIND: crash (the process aborts), hang (the case never returns), device_lost (the case sees
// VK_ERROR_DEVICE_LOST), fail (the case fails), flaky (fails on the first attempt, passes on retries).
// The first matching rule wins. The fault replaces the case, support checks included, so it fires on any
// device. Unset in every real run.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/case.h"

namespace ser {

enum class Fault { Crash, Hang, DeviceLost, Fail, Flaky };

struct FaultRule {
  std::string pattern;
  Fault fault;
};

// Throws std::invalid_argument naming the bad rule.
std::vector<FaultRule> parseFaults(std::string_view spec);
// The rules in SER_FAULT_INJECT (none when unset).
std::vector<FaultRule> faultsFromEnvironment();

std::optional<Fault> faultFor(const std::vector<FaultRule>& rules, const std::string& name);
// `c` with its support checks and run replaced by the fault. `attempt` counts from 0 (0: first run).
Case withFault(const Case& c, Fault fault, int attempt);

}  // namespace ser

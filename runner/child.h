// The child side of the isolating runner (ser-suite --child NAME...): opens the device, sends the device
// report, runs the named cases in order and sends START/END around each (child_protocol.h). After a case
// ends in Crash or Timeout (device lost, GPU hang) it exits: the device may be unusable, and the parent
// starts a fresh child for the rest of the batch.
#pragma once

#include <string>
#include <vector>

#include "framework/core/case.h"
#include "framework/vk/instance.h"
#include "runner/fault_inject.h"

namespace ser {

struct ChildOptions {
  std::string device;
  ValidationMode validation = ValidationMode::Auto;
  SerEmulation emulation = SerEmulation::Auto;
  int attempt = 0;
  std::vector<FaultRule> faults;
};

// Returns the process's exit status (kExitNoDevice when there is no device).
int runChild(const ChildOptions& options, const std::vector<const Case*>& cases);

}  // namespace ser

// The parent side of the isolating runner: runs cases in child processes (child.h), a batch per child,
// up to `jobs` children at once, and turns what goes wrong into records: a child that dies during a case
// (signal, abort, exit) gives that case Crash, a child that makes no progress within the timeout is killed
// and the case gets Timeout; either way with what the child printed. The rest of the batch then goes to a
// fresh child, and the run goes on to the end. The parent itself never touches Vulkan.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/record.h"

namespace ser {

struct SupervisorOptions {
  std::vector<std::string> childCommand;  // the command that starts a child, up to the case names
  unsigned jobs = 1;
  size_t batchSize = 500;
  double timeoutSeconds = 60;  // per case: no START or END within this many seconds is a hang
};

class SupervisorEvents {
 public:
  virtual ~SupervisorEvents() = default;
  virtual void device(const nlohmann::json& message) = 0;  // each child's DEVICE message
  virtual void finished(CaseRecord record) = 0;            // in the order cases end
  virtual void tick() {}                                   // about twice a second
};

// Runs every case in `cases` once; `attempt` (0: first run, then retries) reaches the children. Returns
// nothing when each case has a record, or what a child printed when it found no Vulkan device.
std::optional<std::string> supervise(const SupervisorOptions& options, const std::vector<std::string>& cases,
                                     int attempt, SupervisorEvents& events);

// How to start ser-suite again: $SER_SELF_EXEC when set (the bundle's run script, which goes through the
// bundled dynamic loader), else /proc/self/exe.
std::string selfExecutable();

}  // namespace ser

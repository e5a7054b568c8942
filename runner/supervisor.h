// The parent side of the isolating runner: runs cases in child processes (child.h) of the shared pool
// (process_pool.h), a batch per child, up to `jobs` children at once, and turns what goes wrong into
// records: a child that dies during a case (signal, abort, exit) gives that case Crash, a child that makes
// no progress within the timeout is killed and the case gets Timeout; either way with what the child
// printed. The rest of the batch then goes to a fresh child, and the run goes on to the end. The parent
// itself never touches Vulkan.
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
  double timeoutSeconds = 60;  // per case: no START or END within this many seconds is a hang (finite, > 0)
};

class SupervisorEvents {
 public:
  virtual ~SupervisorEvents() = default;
  virtual void device(const nlohmann::json& message) = 0;  // each child's DEVICE message
  virtual void finished(CaseRecord record) = 0;            // in the order cases end
  virtual void tick() {}                                   // about twice a second
  // Checked after every event and tick: true ends the run at once (a signal, a results file that cannot be
  // written); the children are killed and the cases not ended get no record.
  virtual bool stopRequested() { return false; }
};

// Why a run could not start: the first child ended before it reported a device (no device, a device it
// could not open, a crash or hang while opening it). Nothing can run, so the run ends at once.
struct SetupFailure {
  int exitCode;         // kExitNoDevice, or the child's kExitBadInput
  std::string message;  // what the child printed, then what happened to it
};

// Runs every case in `cases` once; `attempt` (0: first run, then retries) reaches the children. Returns
// nothing when each case has a record (or the events asked to stop), or the setup failure that ended the
// run. On the first attempt a child that ends before any child of the run reported a device is a setup
// failure; on a retry (the device answered before) it is the Crash of the case it was to run.
std::optional<SetupFailure> supervise(const SupervisorOptions& options, const std::vector<std::string>& cases,
                                      int attempt, SupervisorEvents& events);

// How to start ser-suite again: $SER_SELF_EXEC when set (the bundle's run script, which goes through the
// bundled dynamic loader), else /proc/self/exe.
std::string selfExecutable();

}  // namespace ser

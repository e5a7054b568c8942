// ser-mutate's workers: children of the shared process pool (runner/process_pool.h) that take job after
// job, each on the Vulkan instance it made once; a job is one mutant, or one slice of the unmutated
// discovery run. A job that crashes or hangs its worker (a mutant that sends the driver off into the
// weeds) ends that worker only: the parent reports the job with how it ended and starts a fresh worker
// for the rest.
//
// Workers are forked, not started again: the parent never makes a Vulkan instance, so forking is safe.
// Jobs are text lines the parent hands out one at a time as workers become free (so the parent can order
// later jobs by what earlier ones found); a job's output is every line the worker wrote while running it.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace ser::mutation {

struct WorkerOptions {
  unsigned workers = 1;
  double jobSeconds = 60;  // a job still running after this is a hang: its worker is killed
};

// Runs in the worker: `job` is a line from next(); what it writes to `out` comes back to done().
using JobRunner = std::function<void(const std::string& job, std::ostream& out)>;

struct JobEnd {
  std::string job;     // the line handed out
  std::string output;  // what the worker wrote while running it
  // The worker's wait status where the job ended it (a crash, or the kill after jobSeconds); nothing
  // where the job returned.
  std::optional<int> death;
  bool timedOut = false;  // it ran past jobSeconds
};

// `makeRunner` runs once in each worker, before its first job (make the Vulkan instance there). `next`
// gives the next job, or nothing when there is none left; it is not called again once `stop` says so (a
// SIGTERM: the jobs running end, no new one starts). `done` gets each job as it ends, in the parent.
// Throws when a worker ends outside a job with a failure (it could not start) or a job's runner throws.
void runWorkers(const WorkerOptions& options, const std::function<JobRunner()>& makeRunner,
                const std::function<std::optional<std::string>()>& next,
                const std::function<void(const JobEnd&)>& done, const std::function<bool()>& stop);

}  // namespace ser::mutation

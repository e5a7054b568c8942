// Worker processes for ser-mutate: jobs (one mutant, or one slice of the unmutated discovery run) run in
// forked children, several at once, each child taking job after job on the Vulkan instance it made once.
// A job that crashes or hangs its child (a mutant that sends the driver off into the weeds) ends that child
// only: the parent reports the job with the child's wait status and starts a fresh child for the rest.
//
// The parent never makes a Vulkan instance, so forking is safe. Jobs are text lines the parent hands out
// one at a time as children become free (so the parent can order later jobs by what earlier ones found);
// a job's output is every line the child wrote while running it.
#pragma once

#include <csignal>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace ser::mutation {

struct PoolOptions {
  unsigned workers = 1;
  unsigned jobSeconds = 60;  // a job still running after this is ended by SIGALRM (a hang)
};

// Runs in the child: `job` is a line from next(); what it writes to `out` comes back to done().
using JobRunner = std::function<void(const std::string& job, std::ostream& out)>;

struct JobEnd {
  std::string job;     // the line handed out
  std::string output;  // what the child wrote while running it
  // The child's wait status where the job ended it (crash, SIGALRM); nothing where the job returned.
  std::optional<int> death;
};

// `makeRunner` runs once in each child, before its first job (make the Vulkan instance there). `next`
// gives the next job, or nothing when there is none left; it is not called again once `stop` is set (a
// SIGTERM: the jobs running end, no new one starts). `done` gets each job as it ends, in the parent.
// Throws when a child dies outside a job (it could not start) or a job's runner throws.
void runPool(const PoolOptions& options, const std::function<JobRunner()>& makeRunner,
             const std::function<std::optional<std::string>()>& next, const std::function<void(const JobEnd&)>& done,
             const volatile std::sig_atomic_t& stop);

}  // namespace ser::mutation

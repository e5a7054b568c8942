// Child processes watched from a parent that never touches Vulkan (so forking is safe): the isolating
// runner's children (supervisor.h: ser-suite started again, one batch each) and ser-mutate's workers
// (tools/mutate/workers.h: forked, job after job on one Vulkan instance) are both children of this pool.
//
// Each child writes to a pipe the parent reads (and, when asked, reads an input pipe the parent writes).
// It runs in its own process group, so that killing it kills whatever it started too, and it dies with
// the parent (PR_SET_PDEATHSIG), so that killing the parent leaves nothing running. A child that makes no
// progress (its start, or progress()) for the timeout is killed; every child is reaped, and its owner told
// its wait status and whether the timeout ended it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace ser {

class ProcessPool {
 public:
  using Id = uint64_t;  // a child of this pool, never reused

  struct Ended {
    int status = 0;         // waitpid's
    bool timedOut = false;  // the pool killed it for making no progress
  };

  struct Handlers {
    std::function<void(Id, std::string_view bytes)> output;  // what the child wrote, as it arrives
    std::function<void(Id, const Ended&)> ended;             // after the last output; the child is gone
    std::function<bool()> stop;  // checked after each call above: true makes wait() return at once
  };

  // `timeoutSeconds`: finite and > 0.
  explicit ProcessPool(double timeoutSeconds);
  ~ProcessPool();  // kills and reaps the children still there
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  // Forks a child that calls body(input, output): `output` is the write end of the pipe the parent reads,
  // `input` the read end of the pipe send() writes (-1 without `withInput`). The body must not return (it
  // execs or _exits; a return is _exit(127)). stdout and stderr are flushed first, so that nothing the
  // parent printed is printed twice.
  Id start(const std::function<void(int input, int output)>& body, bool withInput = false);
  // Writes to the child's input. False when the child is gone or has no input (its end comes next); a
  // child gone does not take the parent with it (no SIGPIPE).
  bool send(Id child, std::string_view text);
  void closeInput(Id child);
  // The child made progress: its timeout starts again.
  void progress(Id child);

  // Waits up to half a second (less when a timeout falls due sooner) for output, hands it on, kills the
  // children whose timeout passed, and reaps those that ended.
  void wait(const Handlers& handlers);
  // SIGKILL to every child's process group, and reaps them (no handler is called).
  void killAll();

  size_t size() const { return children_.size(); }

 private:
  using Clock = std::chrono::steady_clock;
  struct Child {
    pid_t pid = -1;
    int output = -1, input = -1;
    Clock::time_point lastProgress;
    bool timedOut = false;
  };

  double timeoutSeconds_;
  Id nextId_ = 0;
  std::map<Id, Child> children_;  // in the order they started
};

}  // namespace ser

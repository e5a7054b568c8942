#include "runner/supervisor.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>

#include "runner/child_protocol.h"
#include "runner/exit_codes.h"
#include "runner/process_pool.h"

namespace ser {

namespace {

using Clock = std::chrono::steady_clock;

// What a record keeps of a child's output: the end, where the failure is.
constexpr size_t kOutputLimit = 64 * 1024;

void appendCapped(std::string& out, const std::string& text) {
  out += text;
  if (out.size() > kOutputLimit) {
    const size_t cut = out.size() - kOutputLimit;
    out = "[... " + std::to_string(cut) + " bytes left out ...]\n" + out.substr(cut);
  }
}

struct Child {
  std::vector<std::string> batch;
  size_t next = 0;         // the first case of the batch without a record
  size_t ended = 0;        // records this child sent
  bool running = false;    // START sent, END not yet
  bool sawDevice = false;
  bool stoppedAfterFault = false;  // its last record was Crash/Timeout: it exits by design
  Clock::time_point caseStart = Clock::now();
  MessageReader reader;
  std::string output;  // printed since the last END
};

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The child's body: ser-suite --child with the batch, its stdout and stderr the pool's pipe.
[[noreturn]] void execChild(const std::vector<std::string>& args, int output) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  dup2(output, 1);
  dup2(output, 2);
  const int devnull = open("/dev/null", O_RDONLY);
  if (devnull >= 0) dup2(devnull, 0);
  // The child runs exactly its batch: GoogleTest's sharding and filter variables would cut it down.
  for (const char* v : {"GTEST_TOTAL_SHARDS", "GTEST_SHARD_INDEX", "GTEST_FILTER", "GTEST_OUTPUT"}) unsetenv(v);
  execv(argv[0], argv.data());
  const std::string msg = std::string("ser-suite: cannot start ") + argv[0] + ": " + std::strerror(errno) + "\n";
  (void)!write(2, msg.data(), msg.size());
  _exit(127);
}

std::string describeExit(int status) {
  if (WIFSIGNALED(status))
    return "the process was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "the process exited with status " + std::to_string(WEXITSTATUS(status));
}

class Run {
 public:
  Run(const SupervisorOptions& o, int attempt, SupervisorEvents& e)
      : options_(o), attempt_(attempt), events_(e), pool_(o.timeoutSeconds) {}

  std::optional<SetupFailure> go(const std::vector<std::string>& cases) {
    const size_t jobs = std::max(1u, options_.jobs);
    // Batches no larger than an even share, so that every job gets work.
    const size_t size = std::max<size_t>(1, std::min(options_.batchSize, (cases.size() + jobs - 1) / jobs));
    for (size_t i = 0; i < cases.size(); i += size)
      queue_.emplace_back(cases.begin() + i, cases.begin() + std::min(cases.size(), i + size));
    const ProcessPool::Handlers handlers{
        [this](ProcessPool::Id id, std::string_view bytes) { output(id, bytes); },
        [this](ProcessPool::Id id, const ProcessPool::Ended& e) { end(id, e); },
        [this] { return setupFailure_ || events_.stopRequested(); }};
    while (!queue_.empty() || pool_.size() > 0) {
      while (pool_.size() < jobs && !queue_.empty()) {
        spawn(std::move(queue_.front()));
        queue_.pop_front();
      }
      pool_.wait(handlers);
      if (setupFailure_ || events_.stopRequested()) break;
      events_.tick();
    }
    pool_.killAll();  // only after a setup failure or a stop: stop the others
    return setupFailure_;
  }

 private:
  void spawn(std::vector<std::string> batch) {
    std::vector<std::string> args = options_.childCommand;
    args.push_back("--attempt");
    args.push_back(std::to_string(attempt_));
    args.insert(args.end(), batch.begin(), batch.end());
    const ProcessPool::Id id = pool_.start([&args](int, int output) { execChild(args, output); });
    children_[id].batch = std::move(batch);
  }

  void output(ProcessPool::Id id, std::string_view bytes) {
    Child& c = children_.at(id);
    c.reader.feed(bytes);
    handleEvents(id, c);
  }

  void handleEvents(ProcessPool::Id id, Child& c) {
    for (auto& e : c.reader.take()) {
      if (!e.message) {
        appendCapped(c.output, e.payload);
        continue;
      }
      pool_.progress(id);
      if (e.type == "DEVICE") {
        c.sawDevice = deviceSeen_ = true;
        try {
          events_.device(nlohmann::json::parse(e.payload));
        } catch (const nlohmann::json::exception& ex) {
          appendCapped(c.output, std::string("ser-suite: malformed DEVICE message: ") + ex.what() + "\n");
        }
      } else if (e.type == "START") {
        c.running = true;
        c.caseStart = Clock::now();
      } else if (e.type == "END" && c.next < c.batch.size()) {
        CaseRecord r;
        try {
          r = recordFromJson(nlohmann::json::parse(e.payload));
        } catch (const std::exception& ex) {
          r.name = c.batch[c.next];
          r.result = Result::fail(std::string("the child sent a malformed record: ") + ex.what());
        }
        if (isFailure(r.result.status)) r.output = c.output;
        c.output.clear();
        c.running = false;
        c.stoppedAfterFault = r.result.status == Status::Crash || r.result.status == Status::Timeout;
        ++c.next;
        ++c.ended;
        events_.finished(std::move(r));
      }
    }
  }

  // The child is gone: records what it left unfinished.
  void end(ProcessPool::Id id, const ProcessPool::Ended& ended) {
    Child c = std::move(children_.at(id));
    children_.erase(id);
    c.reader.finish();
    handleEvents(id, c);
    const int status = ended.status;
    if (!c.sawDevice && !deviceSeen_) {
      // No child of this run has opened the device yet, and this one ended first: a device or setup
      // error (no such device, a bad --device, the driver crashing or hanging in device creation). Every
      // other child would end the same way; blaming cases for it would take the whole run.
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      std::string what = ended.timedOut ? "made no progress within " + formatSeconds(options_.timeoutSeconds) + " and was killed"
                                        : describeExit(status).substr(std::string("the process ").size());
      setupFailure_ = SetupFailure{code == kExitBadInput ? kExitBadInput : kExitNoDevice,
                                   c.output + (code == kExitNoDevice || code == kExitBadInput
                                                   ? ""
                                                   : "ser-suite: no Vulkan device: the first child process " + what +
                                                         " before it reported a device: the run cannot go on\n")};
      return;
    }
    if (c.next >= c.batch.size()) return;
    // Blame the case that was running; and when the child ended without finishing any case (it died
    // while starting, say), blame the next one too, so that a run always moves on.
    if (c.running || ended.timedOut || (c.ended == 0 && !c.stoppedAfterFault)) {
      CaseRecord r;
      r.name = c.batch[c.next];
      r.seconds = secondsSince(c.caseStart);
      const std::string when = c.running ? "" : " before the case started";
      r.result = ended.timedOut ? Result{Status::Timeout, "no progress within " + formatSeconds(options_.timeoutSeconds) +
                                                              when + ": the process was killed"}
                                : Result{Status::Crash, describeExit(status) + when};
      r.output = c.output;
      ++c.next;
      events_.finished(std::move(r));
    }
    if (c.next < c.batch.size()) queue_.emplace_front(c.batch.begin() + c.next, c.batch.end());
  }

  static std::string formatSeconds(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g s", s);
    return buf;
  }

  const SupervisorOptions& options_;
  int attempt_;
  SupervisorEvents& events_;
  ProcessPool pool_;
  std::map<ProcessPool::Id, Child> children_;
  std::deque<std::vector<std::string>> queue_;
  std::optional<SetupFailure> setupFailure_;
  bool deviceSeen_ = attempt_ > 0;  // a retry: the device answered the first attempt
};

}  // namespace

std::optional<SetupFailure> supervise(const SupervisorOptions& options, const std::vector<std::string>& cases,
                                      int attempt, SupervisorEvents& events) {
  if (cases.empty()) return std::nullopt;
  return Run(options, attempt, events).go(cases);
}

std::string selfExecutable() {
  if (const char* self = std::getenv("SER_SELF_EXEC"); self && *self) return self;
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the ser-suite executable (/proc/self/exe); set SER_SELF_EXEC");
  return std::string(buf, static_cast<size_t>(n));
}

}  // namespace ser

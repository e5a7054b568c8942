#include "tools/mutate/workers.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "runner/process_pool.h"

namespace ser::mutation {

namespace {

// Marks, on lines of their own, the end of a job's output and a runner that threw (the record separator:
// no case message holds it).
const std::string kEnd = "\x1e" "end";
const std::string kError = "\x1e" "error ";

// Writes through to a file descriptor at every flush (std::endl), so that the parent knows which case ran
// when a crash ends the worker.
struct FdBuf : std::stringbuf {
  int fd;
  explicit FdBuf(int f) : fd(f) {}
  int sync() override {
    const std::string s = str();
    for (size_t done = 0; done < s.size();) {
      const ssize_t n = write(fd, s.data() + done, s.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return -1;
      done += static_cast<size_t>(n);
    }
    str("");
    return 0;
  }
};

[[noreturn]] void workerMain(int jobFd, int outFd, const std::function<JobRunner()>& makeRunner) {
  // A SIGTERM or SIGINT is the parent's to handle (it lets the running jobs end).
  signal(SIGTERM, SIG_IGN);
  signal(SIGINT, SIG_IGN);
  FdBuf buf(outFd);
  std::ostream out(&buf);
  FILE* jobs = fdopen(jobFd, "r");
  int status = 0;
  try {
    const JobRunner run = makeRunner();
    char* line = nullptr;
    size_t cap = 0;
    for (ssize_t n; (n = getline(&line, &cap, jobs)) > 0;) {
      std::string job(line, static_cast<size_t>(n));
      if (job.back() == '\n') job.pop_back();
      run(job, out);
      out << kEnd << std::endl;
    }
  } catch (const std::exception& e) {
    out << "\n" << kError << e.what() << std::endl;
    status = 5;
  }
  out.flush();
  std::cout.flush();
  std::cerr.flush();
  _exit(status);
}

struct Worker {
  std::string pending;             // output not yet split into lines
  std::optional<std::string> job;  // the job running
  std::string output;              // its output so far
  bool listEnded = false;          // its input is closed: it exits when its job ends
  size_t jobsDone = 0;
};

std::string describe(int status) {
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "exit " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

void runWorkers(const WorkerOptions& options, const std::function<JobRunner()>& makeRunner,
                const std::function<std::optional<std::string>()>& next,
                const std::function<void(const JobEnd&)>& done, const std::function<bool()>& stop) {
  ProcessPool pool(options.jobSeconds);
  std::map<ProcessPool::Id, Worker> workers;
  bool exhausted = false;
  std::vector<std::string> again;  // jobs handed to a worker that had already ended: handed out again

  const auto spawn = [&] {
    workers[pool.start([&](int input, int output) { workerMain(input, output, makeRunner); }, true)];
  };
  // Hands out the next job, or ends the worker's list (it exits when it reads the end of its input).
  const auto feed = [&](ProcessPool::Id id, Worker& w) {
    if (w.job || w.listEnded) return;
    std::optional<std::string> job;
    if (!again.empty() && !stop()) {
      job = again.back();
      again.pop_back();
    } else if (!exhausted && !stop()) {
      job = next();
      if (!job) exhausted = true;
    }
    if (job && !pool.send(id, *job + "\n")) again.push_back(*job), job.reset();  // gone: its end comes next
    if (!job) {
      pool.closeInput(id);
      w.listEnded = true;
      return;
    }
    pool.progress(id);  // the job's time starts
    w.job = std::move(job);
    w.output.clear();
  };
  const ProcessPool::Handlers handlers{
      [&](ProcessPool::Id id, std::string_view bytes) {
        Worker& w = workers.at(id);
        w.pending.append(bytes);
        for (size_t nl; (nl = w.pending.find('\n')) != std::string::npos;) {
          const std::string line = w.pending.substr(0, nl);
          w.pending.erase(0, nl + 1);
          if (line == kEnd && w.job) {
            pool.progress(id);  // its time to exit, when its list has ended
            ++w.jobsDone;
            const std::string job = std::move(*w.job);
            w.job.reset();
            done({job, std::exchange(w.output, {}), std::nullopt, false});
          } else if (line.rfind(kError, 0) == 0) {
            throw std::runtime_error("worker: " + line.substr(kError.size()) +
                                     (w.job ? " (job: " + w.job->substr(0, 80) + ")" : ""));
          } else if (w.job) {
            w.output += line + "\n";
          }
        }
      },
      // The worker ended: after its list (exit 0), inside a job (a crash, the timeout), or before its first.
      [&](ProcessPool::Id id, const ProcessPool::Ended& e) {
        Worker w = std::move(workers.at(id));
        workers.erase(id);
        if (w.job) {
          done({*w.job, std::move(w.output) + w.pending, e.status, e.timedOut});
          if ((!exhausted || !again.empty()) && !stop()) spawn();
        } else if (!WIFEXITED(e.status) || WEXITSTATUS(e.status) != 0) {
          throw std::runtime_error(w.jobsDone ? "a worker ended after its last job (" + describe(e.status) + ")"
                                              : "a worker ended outside a job (" + describe(e.status) +
                                                    "): it could not start");
        }
      },
      [] { return false; }};

  for (unsigned i = 0; i < std::max(1u, options.workers); ++i) spawn();
  while (pool.size() > 0) {
    for (auto& [id, w] : workers) feed(id, w);
    pool.wait(handlers);
  }
}

}  // namespace ser::mutation

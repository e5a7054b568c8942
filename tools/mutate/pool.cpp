#include "tools/mutate/pool.h"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ser::mutation {

namespace {

// Marks, on lines of their own, the end of a job's output and a runner that threw (the record separator:
// no case message holds it).
const std::string kEnd = "\x1e" "end";
const std::string kError = "\x1e" "error ";

// Writes through to a file descriptor at every flush (std::endl), so that the parent knows which case ran
// when a crash ends the child.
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

[[noreturn]] void childMain(int jobFd, int outFd, const std::function<JobRunner()>& makeRunner) {
  // A SIGTERM or SIGINT is the parent's to handle (it lets the running jobs end); a job cannot outlast
  // its alarm.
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
  pid_t pid = -1;
  int jobFd = -1, outFd = -1;
  std::string pending;             // output not yet split into lines
  std::optional<std::string> job;  // the job running
  std::string output;              // its output so far
};

std::string describe(int status) {
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "exit " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

void runPool(const PoolOptions& options, const std::function<JobRunner()>& makeRunner,
             const std::function<std::optional<std::string>()>& next, const std::function<void(const JobEnd&)>& done,
             const volatile std::sig_atomic_t& stop) {
  std::vector<Worker> workers;
  bool exhausted = false;
  std::vector<std::string> again;  // jobs handed to a worker that had already ended: handed out again
  // A worker that ends between jobs must not take the parent with it (SIGPIPE on the job's write).
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &previous);
  struct Restore {
    struct sigaction& p;
    ~Restore() { sigaction(SIGPIPE, &p, nullptr); }
  } restore{previous};

  const auto spawn = [&]() {
    int jobPipe[2], outPipe[2];
    if (pipe(jobPipe) != 0 || pipe(outPipe) != 0) throw std::runtime_error("pipe failed");
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      // The other workers' pipes stay with the parent: a child holding one would keep that worker from
      // seeing the end of its job list.
      for (const Worker& w : workers) {
        if (w.jobFd >= 0) close(w.jobFd);
        if (w.outFd >= 0) close(w.outFd);
      }
      close(jobPipe[1]);
      close(outPipe[0]);
      const unsigned seconds = options.jobSeconds;
      // The alarm is set here, per job, through a wrapper: the runner itself stays free of it.
      childMain(jobPipe[0], outPipe[1], [&]() -> JobRunner {
        JobRunner run = makeRunner();
        return [run, seconds](const std::string& job, std::ostream& out) {
          alarm(seconds);
          run(job, out);
          alarm(0);
        };
      });
    }
    close(jobPipe[0]);
    close(outPipe[1]);
    Worker w;
    w.pid = pid;
    w.jobFd = jobPipe[1];
    w.outFd = outPipe[0];
    workers.push_back(std::move(w));
  };

  // Hands out the next job, or ends the worker's list (it exits when it reads the end of its pipe).
  const auto feed = [&](Worker& w) {
    if (w.job || w.jobFd < 0) return;
    std::optional<std::string> job;
    if (!again.empty() && !stop) {
      job = again.back();
      again.pop_back();
    } else if (!exhausted && !stop) {
      job = next();
      if (!job) exhausted = true;
    }
    if (!job) {
      close(w.jobFd);
      w.jobFd = -1;
      return;
    }
    const std::string line = *job + "\n";
    if (write(w.jobFd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
      again.push_back(*job);  // the worker is gone: its end of file comes next
      close(w.jobFd);
      w.jobFd = -1;
      return;
    }
    w.job = std::move(job);
    w.output.clear();
  };

  for (unsigned i = 0; i < std::max(1u, options.workers); ++i) spawn();
  while (!workers.empty()) {
    for (Worker& w : workers) feed(w);
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.outFd, POLLIN, 0});
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;  // a SIGTERM: `stop` is set, feed() starts nothing new
      throw std::runtime_error("poll failed");
    }
    for (size_t i = 0; i < workers.size(); ++i) {
      if (!fds[i].revents) continue;
      Worker& w = workers[i];
      char chunk[65536];
      const ssize_t n = read(w.outFd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        w.pending.append(chunk, static_cast<size_t>(n));
        for (size_t nl; (nl = w.pending.find('\n')) != std::string::npos;) {
          const std::string line = w.pending.substr(0, nl);
          w.pending.erase(0, nl + 1);
          if (line == kEnd && w.job) {
            done({*w.job, std::move(w.output), std::nullopt});
            w.job.reset();
            w.output.clear();
          } else if (line.rfind(kError, 0) == 0) {
            throw std::runtime_error("worker: " + line.substr(kError.size()) +
                                     (w.job ? " (job: " + w.job->substr(0, 80) + ")" : ""));
          } else if (w.job) {
            w.output += line + "\n";
          }
        }
        continue;
      }
      // The worker ended: after its list (exit 0), or inside a job (crash, alarm), or before its first.
      int status = 0;
      waitpid(w.pid, &status, 0);
      close(w.outFd);
      if (w.jobFd >= 0) close(w.jobFd);
      std::optional<std::string> job = std::move(w.job);
      std::string output = std::move(w.output) + w.pending;
      workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(i));
      if (job) {
        done({*job, std::move(output), status});
        if ((!exhausted || !again.empty()) && !stop) spawn();
      } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw std::runtime_error("a worker ended outside a job (" + describe(status) + "): it could not start");
      }
      break;  // `fds` no longer matches `workers`
    }
  }
}

}  // namespace ser::mutation

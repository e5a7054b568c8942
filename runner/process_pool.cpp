#include "runner/process_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <vector>

namespace ser {

namespace {

[[noreturn]] void fail(const char* what) { throw std::runtime_error(std::string(what) + ": " + std::strerror(errno)); }

void closeFd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

}  // namespace

ProcessPool::ProcessPool(double timeoutSeconds) : timeoutSeconds_(timeoutSeconds) {
  if (!(timeoutSeconds > 0) || !std::isfinite(timeoutSeconds))
    throw std::invalid_argument("ProcessPool: the timeout must be finite and > 0");
}

ProcessPool::~ProcessPool() { killAll(); }

ProcessPool::Id ProcessPool::start(const std::function<void(int input, int output)>& body, bool withInput) {
  int out[2], in[2] = {-1, -1};
  if (pipe2(out, O_CLOEXEC) != 0) fail("pipe");
  if (withInput && pipe2(in, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    fail("pipe");
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) fail("fork");
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before the line above
    // The other children's pipes stay with the parent: a child holding one would keep that child from
    // seeing the end of its input, and the parent from seeing the end of its output.
    for (auto& [id, c] : children_) {
      closeFd(c.output);
      closeFd(c.input);
    }
    close(out[0]);
    if (in[1] >= 0) close(in[1]);
    body(in[0], out[1]);
    _exit(127);
  }
  close(out[1]);
  if (in[0] >= 0) close(in[0]);
  Child c;
  c.pid = pid;
  c.output = out[0];
  c.input = in[1];
  c.lastProgress = Clock::now();
  const Id id = nextId_++;
  children_.emplace(id, c);
  return id;
}

bool ProcessPool::send(Id child, std::string_view text) {
  const auto it = children_.find(child);
  if (it == children_.end() || it->second.input < 0) return false;
  // SIGPIPE is held back around the write, and one the write raised (the child is gone) taken away.
  sigset_t pipeSignal, previous;
  sigemptyset(&pipeSignal);
  sigaddset(&pipeSignal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSignal, &previous);
  bool ok = true;
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = write(it->second.input, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    done += static_cast<size_t>(n);
  }
  if (!ok && errno == EPIPE) {
    const timespec now{};
    sigtimedwait(&pipeSignal, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return ok;
}

void ProcessPool::closeInput(Id child) {
  if (const auto it = children_.find(child); it != children_.end()) closeFd(it->second.input);
}

void ProcessPool::progress(Id child) {
  if (const auto it = children_.find(child); it != children_.end()) it->second.lastProgress = Clock::now();
}

void ProcessPool::wait(const Handlers& handlers) {
  const auto secondsSince = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  std::vector<pollfd> fds;
  std::vector<Id> ids;
  int timeoutMs = 500;
  for (const auto& [id, c] : children_) {
    fds.push_back({c.output, POLLIN, 0});
    ids.push_back(id);
    // Clamped in double before the cast: a huge timeout must not overflow int (a negative or zero poll
    // timeout would spin a core).
    const double leftMs = (timeoutSeconds_ - secondsSince(c.lastProgress)) * 1000 + 1;
    if (!c.timedOut) timeoutMs = std::min(timeoutMs, static_cast<int>(std::clamp(leftMs, 0.0, 500.0)));
  }
  if (poll(fds.data(), fds.size(), timeoutMs) < 0 && errno != EINTR) fail("poll");
  for (size_t i = 0; i < fds.size(); ++i) {
    const auto it = children_.find(ids[i]);
    Child& c = it->second;
    bool eof = false;
    if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
      char buf[65536];
      const ssize_t n = read(c.output, buf, sizeof buf);
      if (n > 0) handlers.output(ids[i], std::string_view(buf, static_cast<size_t>(n)));
      else if (n == 0 || errno != EINTR) eof = true;
      if (handlers.stop()) return;
    }
    if (!eof && !c.timedOut && secondsSince(c.lastProgress) > timeoutSeconds_) {
      c.timedOut = true;  // its pipe closes once it is dead, and it is reaped then
      kill(-c.pid, SIGKILL);
      kill(c.pid, SIGKILL);
    }
    if (!eof) continue;
    closeFd(c.output);
    closeFd(c.input);
    Ended ended;
    ended.timedOut = c.timedOut;
    while (waitpid(c.pid, &ended.status, 0) < 0 && errno == EINTR) {
    }
    children_.erase(it);
    handlers.ended(ids[i], ended);
    if (handlers.stop()) return;
  }
}

void ProcessPool::killAll() {
  for (auto& [id, c] : children_) {
    kill(-c.pid, SIGKILL);
    kill(c.pid, SIGKILL);
    closeFd(c.output);
    closeFd(c.input);
    while (waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  children_.clear();
}

}  // namespace ser

// The child-process pool of the isolating runner and ser-mutate, without a device: output and exit
// statuses come back, input reaches the child, a child without progress is killed with what it started,
// progress() holds the timeout off, stop() ends a wait at once, and children die with their parent.
#include "runner/process_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>

namespace ser {
namespace {

// Runs the pool until every child ended: each child's output and end, by id.
struct Collected {
  std::map<ProcessPool::Id, std::string> output;
  std::map<ProcessPool::Id, ProcessPool::Ended> ended;
};
Collected runAll(ProcessPool& pool, std::function<void(ProcessPool::Id, const std::string&)> onOutput = nullptr) {
  Collected c;
  const ProcessPool::Handlers handlers{
      [&](ProcessPool::Id id, std::string_view bytes) {
        c.output[id] += bytes;
        if (onOutput) onOutput(id, c.output[id]);
      },
      [&](ProcessPool::Id id, const ProcessPool::Ended& e) { c.ended[id] = e; }, [] { return false; }};
  while (pool.size() > 0) pool.wait(handlers);
  return c;
}

void writeText(int fd, const std::string& text) { (void)!write(fd, text.data(), text.size()); }

// Whether the process is gone: no such process, or a zombie that nobody has reaped yet.
bool gone(pid_t pid) {
  if (kill(pid, 0) != 0) return true;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pidField, comm, state;
  stat >> pidField >> comm >> state;
  return !stat || state == "Z";
}

bool goneWithin(pid_t pid, std::chrono::seconds limit) {
  for (auto end = std::chrono::steady_clock::now() + limit; std::chrono::steady_clock::now() < end;) {
    if (gone(pid)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return gone(pid);
}

TEST(ProcessPool, OutputAndExitStatusComeBackPerChild) {
  ProcessPool pool(10);
  const auto a = pool.start([](int, int out) {
    writeText(out, "from a\n");
    _exit(3);
  });
  const auto b = pool.start([](int, int out) {
    writeText(out, "from b\n");
    abort();
  });
  const Collected c = runAll(pool);
  EXPECT_EQ(c.output.at(a), "from a\n");
  EXPECT_EQ(c.output.at(b), "from b\n");
  ASSERT_TRUE(WIFEXITED(c.ended.at(a).status));
  EXPECT_EQ(WEXITSTATUS(c.ended.at(a).status), 3);
  ASSERT_TRUE(WIFSIGNALED(c.ended.at(b).status));
  EXPECT_EQ(WTERMSIG(c.ended.at(b).status), SIGABRT);
  EXPECT_FALSE(c.ended.at(a).timedOut);
  EXPECT_EQ(pool.size(), 0u);
}

TEST(ProcessPool, ABodyThatReturnsExits127) {
  ProcessPool pool(10);
  const auto id = pool.start([](int, int) {});
  const Collected c = runAll(pool);
  ASSERT_TRUE(WIFEXITED(c.ended.at(id).status));
  EXPECT_EQ(WEXITSTATUS(c.ended.at(id).status), 127);
}

TEST(ProcessPool, InputReachesTheChildAndItsEndIsTheEndOfFile) {
  ProcessPool pool(10);
  // Echoes its input back until the end of file, then exits 0.
  const auto id = pool.start(
      [](int in, int out) {
        char buf[256];
        for (ssize_t n; (n = read(in, buf, sizeof buf)) > 0;) writeText(out, std::string(buf, static_cast<size_t>(n)));
        _exit(0);
      },
      true);
  EXPECT_TRUE(pool.send(id, "one\n"));
  bool sentTwo = false;
  const Collected c = runAll(pool, [&](ProcessPool::Id child, const std::string& soFar) {
    if (soFar == "one\n") sentTwo = pool.send(child, "two\n");
    if (soFar == "one\ntwo\n") pool.closeInput(child);
  });
  EXPECT_TRUE(sentTwo);
  EXPECT_EQ(c.output.at(id), "one\ntwo\n");
  EXPECT_TRUE(WIFEXITED(c.ended.at(id).status) && WEXITSTATUS(c.ended.at(id).status) == 0);
}

TEST(ProcessPool, SendingToAChildWhoseInputIsGoneIsFalseNotSigpipe) {
  ProcessPool pool(10);
  const auto id = pool.start(
      [](int in, int out) {
        close(in);
        writeText(out, "closed\n");
        sleep(30);
        _exit(0);
      },
      true);
  bool sent = true;
  const ProcessPool::Handlers handlers{[&](ProcessPool::Id, std::string_view) { sent = pool.send(id, "job\n"); },
                                       [](ProcessPool::Id, const ProcessPool::Ended&) {}, [&] { return !sent; }};
  while (sent && pool.size() > 0) pool.wait(handlers);
  EXPECT_FALSE(sent);  // EPIPE, and this process is still here
  pool.killAll();
  EXPECT_FALSE(pool.send(id, "job\n"));  // no such child any more
}

TEST(ProcessPool, AChildWithoutProgressIsKilledWithWhatItStarted) {
  ProcessPool pool(0.3);
  const auto id = pool.start([](int, int out) {
    const pid_t grandchild = fork();
    if (grandchild == 0) {
      sleep(30);
      _exit(0);
    }
    writeText(out, std::to_string(grandchild) + "\n");
    sleep(30);
    _exit(0);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const Collected c = runAll(pool);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  ASSERT_TRUE(c.ended.at(id).timedOut);
  EXPECT_TRUE(WIFSIGNALED(c.ended.at(id).status) && WTERMSIG(c.ended.at(id).status) == SIGKILL);
  EXPECT_TRUE(goneWithin(std::stoi(c.output.at(id)), std::chrono::seconds(5)));  // its process group went too
}

TEST(ProcessPool, ProgressHoldsTheTimeoutOff) {
  ProcessPool pool(0.5);
  // Writes a line every 0.2 s for 1.2 s: each line is progress, so it is never killed.
  const auto id = pool.start([](int, int out) {
    for (int i = 0; i < 6; ++i) {
      usleep(200 * 1000);
      writeText(out, "tick\n");
    }
    _exit(0);
  });
  const Collected c = runAll(pool, [&](ProcessPool::Id child, const std::string&) { pool.progress(child); });
  EXPECT_FALSE(c.ended.at(id).timedOut);
  EXPECT_TRUE(WIFEXITED(c.ended.at(id).status));
}

TEST(ProcessPool, StopEndsTheWaitAtOnceAndKillAllReapsTheRest) {
  ProcessPool pool(10);
  for (int i = 0; i < 2; ++i)
    pool.start([](int, int out) {
      writeText(out, "up\n");
      sleep(30);
      _exit(0);
    });
  bool stop = false, endedCalled = false;
  int outputs = 0;
  const ProcessPool::Handlers handlers{[&](ProcessPool::Id, std::string_view) { stop = ++outputs > 0; },
                                       [&](ProcessPool::Id, const ProcessPool::Ended&) { endedCalled = true; },
                                       [&] { return stop; }};
  while (!stop) pool.wait(handlers);
  EXPECT_EQ(outputs, 1);  // the second child's output waits for the next wait()
  EXPECT_EQ(pool.size(), 2u);
  pool.killAll();
  EXPECT_EQ(pool.size(), 0u);
  EXPECT_FALSE(endedCalled);
}

TEST(ProcessPool, ChildrenDieWithTheParent) {
  // A parent process starts a child that sends its pid here and sleeps, then dies: the child goes with it.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t parent = fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    close(fds[0]);
    ProcessPool pool(60);
    pool.start([&](int, int out) {
      writeText(fds[1], std::to_string(getpid()) + "\n");
      writeText(out, "up\n");
      sleep(30);
      _exit(0);
    });
    bool up = false;
    const ProcessPool::Handlers handlers{[&](ProcessPool::Id, std::string_view) { up = true; },
                                         [](ProcessPool::Id, const ProcessPool::Ended&) {}, [&] { return up; }};
    while (!up) pool.wait(handlers);
    _exit(0);  // no destructor: the pool does not kill it
  }
  close(fds[1]);
  std::string text;  // one line: the child holds the pipe open as long as it lives
  for (char ch; text.find('\n') == std::string::npos && read(fds[0], &ch, 1) == 1;) text += ch;
  close(fds[0]);
  int status = 0;
  waitpid(parent, &status, 0);
  ASSERT_FALSE(text.empty());
  EXPECT_TRUE(goneWithin(std::stoi(text), std::chrono::seconds(5)));
}

}  // namespace
}  // namespace ser

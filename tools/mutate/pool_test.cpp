// The worker pool without a device: jobs that return, crash or hang, several workers, and a stop.
#include "tools/mutate/pool.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <set>

namespace ser::mutation {
namespace {

volatile std::sig_atomic_t gNoStop = 0;

// Jobs "0".."n-1", each answered with "pid PID" and "did JOB"; jobs named in `crash` abort, in `hang` sleep.
std::map<std::string, JobEnd> runJobs(unsigned workers, int n, std::set<std::string> crash = {},
                                      std::set<std::string> hang = {}, const volatile std::sig_atomic_t& stop = gNoStop,
                                      std::function<void()> onDone = nullptr) {
  int handed = 0;
  std::map<std::string, JobEnd> ends;
  runPool(
      {workers, 1},
      [&]() -> JobRunner {
        return [crash, hang](const std::string& job, std::ostream& out) {
          out << "pid " << getpid() << std::endl;
          if (crash.count(job)) abort();
          if (hang.count(job)) sleep(30);
          out << "did " << job << std::endl;
        };
      },
      [&]() -> std::optional<std::string> {
        if (handed == n) return std::nullopt;
        return std::to_string(handed++);
      },
      [&](const JobEnd& e) {
        ends[e.job] = e;
        if (onDone) onDone();
      },
      stop);
  return ends;
}

TEST(Pool, EveryJobRunsOnceAndReturnsItsOutput) {
  const auto ends = runJobs(3, 20);
  ASSERT_EQ(ends.size(), 20u);
  std::set<std::string> pids;
  for (const auto& [job, e] : ends) {
    EXPECT_FALSE(e.death) << job;
    EXPECT_NE(e.output.find("did " + job + "\n"), std::string::npos) << e.output;
    pids.insert(e.output.substr(0, e.output.find('\n')));
  }
  EXPECT_LE(pids.size(), 3u);  // workers take job after job
}

TEST(Pool, ACrashEndsOnlyItsJobAndTheRestRunInAFreshWorker) {
  const auto ends = runJobs(2, 10, {"3"});
  ASSERT_EQ(ends.size(), 10u);
  const JobEnd& crashed = ends.at("3");
  ASSERT_TRUE(crashed.death);
  EXPECT_TRUE(WIFSIGNALED(*crashed.death));
  EXPECT_EQ(WTERMSIG(*crashed.death), SIGABRT);
  EXPECT_NE(crashed.output.find("pid "), std::string::npos);  // what it wrote before the crash comes back
  EXPECT_EQ(crashed.output.find("did 3"), std::string::npos);
  for (const auto& [job, e] : ends)
    if (job != "3") {
      EXPECT_FALSE(e.death) << job;
    }
}

TEST(Pool, AHangIsEndedByTheAlarm) {
  const auto ends = runJobs(1, 3, {}, {"1"});
  ASSERT_EQ(ends.size(), 3u);
  ASSERT_TRUE(ends.at("1").death);
  EXPECT_EQ(WTERMSIG(*ends.at("1").death), SIGALRM);
  EXPECT_FALSE(ends.at("2").death);
}

TEST(Pool, StopLetsRunningJobsEndAndStartsNoNewOne) {
  volatile std::sig_atomic_t stop = 0;
  int seen = 0;
  const auto ends = runJobs(1, 50, {}, {}, stop, [&] {
    if (++seen == 5) stop = 1;
  });
  EXPECT_EQ(ends.size(), 5u);
}

TEST(Pool, AWorkerThatCannotStartIsAnError) {
  EXPECT_THROW(runPool(
                   {2, 1}, []() -> JobRunner { throw std::runtime_error("no device"); },
                   [] { return std::optional<std::string>("job"); }, [](const JobEnd&) {}, gNoStop),
               std::runtime_error);
}

}  // namespace
}  // namespace ser::mutation

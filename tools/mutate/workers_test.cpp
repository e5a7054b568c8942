// ser-mutate's workers without a device: jobs that return, crash or hang, several workers, and a stop.
#include "tools/mutate/workers.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <set>

namespace ser::mutation {
namespace {

// Jobs "0".."n-1", each answered with "pid PID" and "did JOB"; jobs named in `crash` abort, in `hang` sleep.
std::map<std::string, JobEnd> runJobs(unsigned workers, int n, std::set<std::string> crash = {},
                                      std::set<std::string> hang = {}, std::function<bool()> stop = nullptr,
                                      std::function<void()> onDone = nullptr) {
  int handed = 0;
  std::map<std::string, JobEnd> ends;
  runWorkers(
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
      stop ? stop : [] { return false; });
  return ends;
}

TEST(Workers, EveryJobRunsOnceAndReturnsItsOutput) {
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

TEST(Workers, ACrashEndsOnlyItsJobAndTheRestRunInAFreshWorker) {
  const auto ends = runJobs(2, 10, {"3"});
  ASSERT_EQ(ends.size(), 10u);
  const JobEnd& crashed = ends.at("3");
  ASSERT_TRUE(crashed.death);
  EXPECT_TRUE(WIFSIGNALED(*crashed.death));
  EXPECT_EQ(WTERMSIG(*crashed.death), SIGABRT);
  EXPECT_FALSE(crashed.timedOut);
  EXPECT_NE(crashed.output.find("pid "), std::string::npos);  // what it wrote before the crash comes back
  EXPECT_EQ(crashed.output.find("did 3"), std::string::npos);
  for (const auto& [job, e] : ends)
    if (job != "3") {
      EXPECT_FALSE(e.death) << job;
    }
}

TEST(Workers, AHangIsEndedByTheTimeout) {
  const auto ends = runJobs(1, 3, {}, {"1"});
  ASSERT_EQ(ends.size(), 3u);
  ASSERT_TRUE(ends.at("1").death);
  EXPECT_TRUE(ends.at("1").timedOut);
  EXPECT_EQ(WTERMSIG(*ends.at("1").death), SIGKILL);
  EXPECT_FALSE(ends.at("2").death);
  EXPECT_FALSE(ends.at("2").timedOut);
}

TEST(Workers, StopLetsRunningJobsEndAndStartsNoNewOne) {
  bool stop = false;
  int seen = 0;
  const auto ends = runJobs(1, 50, {}, {}, [&] { return stop; }, [&] {
    if (++seen == 5) stop = true;
  });
  EXPECT_EQ(ends.size(), 5u);
}

TEST(Workers, AWorkerThatCannotStartIsAnError) {
  EXPECT_THROW(runWorkers(
                   {2, 1}, []() -> JobRunner { throw std::runtime_error("no device"); },
                   [] { return std::optional<std::string>("job"); }, [](const JobEnd&) {}, [] { return false; }),
               std::runtime_error);
}

}  // namespace
}  // namespace ser::mutation

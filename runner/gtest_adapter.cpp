#include "runner/gtest_adapter.h"

#include <chrono>
#include <iostream>
#include <map>

#include <gtest/gtest.h>

#include "framework/core/session.h"

namespace ser {

namespace {

// The case's own result, handed from the test body to the listener.
std::map<std::string, Result>& results() {
  static std::map<std::string, Result> r;
  return r;
}

class CaseTest : public testing::Test {
 public:
  CaseTest(Session& session, const Case& c) : session_(session), case_(c) {}
  void TestBody() override {
    Result r = runCase(session_, case_);
    results()[case_.name] = r;
    switch (r.status) {
      case Status::Pass: break;
      case Status::NotSupported: GTEST_SKIP() << "NotSupported: " << r.message; break;
      case Status::QualityWarning:
      case Status::CompatibilityWarning: RecordProperty("status", std::string(statusName(r.status))); break;
      default: ADD_FAILURE() << statusName(r.status) << ": " << r.message;
    }
  }

 private:
  Session& session_;
  const Case& case_;
};

class ReportListener : public testing::EmptyTestEventListener {
 public:
  explicit ReportListener(Report& report) : report_(report) {}
  void OnTestStart(const testing::TestInfo&) override { start_ = std::chrono::steady_clock::now(); }
  void OnTestEnd(const testing::TestInfo& info) override {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string name = std::string(info.test_suite_name()) + "." + info.name();
    Result r;
    auto it = results().find(name);
    if (it != results().end()) r = it->second;
    // A failure GoogleTest saw that the case did not report (an assertion in case code) still fails it.
    if (info.result()->Failed() && !isFailure(r.status)) {
      std::string msg;
      for (int i = 0; i < info.result()->total_part_count(); ++i)
        if (info.result()->GetTestPartResult(i).failed()) msg += info.result()->GetTestPartResult(i).message();
      r = Result::fail(msg);
    }
    report_.add(name, r, seconds);
  }

 private:
  Report& report_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

void runWithGoogleTest(Session& session, const std::vector<const Case*>& cases, Report& report) {
  for (const Case* c : cases) {
    const size_t dot = c->name.rfind('.');
    const std::string suite = dot == std::string::npos ? "ser" : c->name.substr(0, dot);
    const std::string test = dot == std::string::npos ? c->name : c->name.substr(dot + 1);
    testing::RegisterTest(suite.c_str(), test.c_str(), nullptr, nullptr, __FILE__, __LINE__,
                          [&session, c]() -> testing::Test* { return new CaseTest(session, *c); });
  }
  auto& listeners = testing::UnitTest::GetInstance()->listeners();
  delete listeners.Release(listeners.default_result_printer());  // the Report prints one line per case
  listeners.Append(new ReportListener(report));
  (void)RUN_ALL_TESTS();
}

}  // namespace ser

#include "runner/gtest_adapter.h"

#include <chrono>
#include <deque>
#include <map>

#include <gtest/gtest.h>

#include "framework/compare/error_stats.h"
#include "framework/core/session.h"
#include "framework/vk/validation.h"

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
    if (stopSignal()) GTEST_SKIP() << kStoppedMessage;  // not reported (SinkListener)
    Result r = runCase(session_, case_);
    if (stopSignal() && r.status == Status::Fail && r.message == kStoppedMessage) return;
    results()[case_.name] = r;
    switch (r.status) {
      case Status::Pass: break;
      case Status::NotSupported: GTEST_SKIP() << "NotSupported: " << r.message; break;
      case Status::QualityWarning:
      case Status::CompatibilityWarning: RecordProperty("ser_status", /* "status" is reserved by GoogleTest */ std::string(statusName(r.status))); break;
      default: ADD_FAILURE() << statusName(r.status) << ": " << r.message;
    }
  }

 private:
  Session& session_;
  const Case& case_;
};

class SinkListener : public testing::EmptyTestEventListener {
 public:
  explicit SinkListener(CaseSink& sink) : sink_(sink) {}
  void OnTestStart(const testing::TestInfo& info) override {
    validationBefore_ = ValidationLog::get().totalErrors();
    sink_.started(std::string(info.test_suite_name()) + "." + info.name());
    start_ = std::chrono::steady_clock::now();
  }
  void OnTestEnd(const testing::TestInfo& info) override {
    CaseRecord record;
    record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    record.name = std::string(info.test_suite_name()) + "." + info.name();
    auto it = results().find(record.name);
    if (it == results().end() && stopSignal()) return;  // never ran: the run was asked to stop
    if (it != results().end()) record.result = it->second;
    // A failure GoogleTest saw that the case did not report (an assertion in case code) still fails it.
    if (info.result()->Failed() && !isFailure(record.result.status)) {
      std::string msg;
      for (int i = 0; i < info.result()->total_part_count(); ++i)
        if (info.result()->GetTestPartResult(i).failed()) msg += info.result()->GetTestPartResult(i).message();
      record.result = Result::fail(msg);
    }
    if (record.result.errors) record.errors = record.result.errors->json();
    record.validationErrors = ValidationLog::get().totalErrors() - validationBefore_;
    sink_.finished(record);
  }

 private:
  CaseSink& sink_;
  std::chrono::steady_clock::time_point start_;
  size_t validationBefore_ = 0;
};

}  // namespace

void runWithGoogleTest(Session& session, const std::vector<const Case*>& cases, CaseSink& sink,
                       const std::vector<FaultRule>& faults, int attempt) {
  std::deque<Case> faulty;  // the replaced cases; they must outlive RUN_ALL_TESTS
  for (const Case* c : cases) {
    if (auto fault = faultFor(faults, c->name)) c = &faulty.emplace_back(withFault(*c, *fault, attempt));
    const size_t dot = c->name.rfind('.');
    const std::string suite = dot == std::string::npos ? "ser" : c->name.substr(0, dot);
    const std::string test = dot == std::string::npos ? c->name : c->name.substr(dot + 1);
    testing::RegisterTest(suite.c_str(), test.c_str(), nullptr, nullptr, __FILE__, __LINE__,
                          [&session, c]() -> testing::Test* { return new CaseTest(session, *c); });
  }
  auto& listeners = testing::UnitTest::GetInstance()->listeners();
  delete listeners.Release(listeners.default_result_printer());  // the sink prints one line per case
  listeners.Append(new SinkListener(sink));
  (void)RUN_ALL_TESTS();
}

}  // namespace ser

#include "runner/report.h"

#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "framework/compare/error_stats.h"
#include "framework/vk/validation.h"

namespace ser {

Report::Report(const DeviceInfo& info, bool validation, std::ostream* progress)
    : info_(info), validation_(validation), progress_(progress ? progress : &std::cout) {}

void Report::add(const std::string& name, const Result& result, double seconds) {
  records_.push_back({name, result, seconds});
  totalSeconds_ += seconds;
  char line[64];
  std::snprintf(line, sizeof line, "%-20s", std::string(statusName(result.status)).c_str());
  *progress_ << line << " " << name;
  std::snprintf(line, sizeof line, " (%.3f s)", seconds);
  *progress_ << line << "\n";
  if (result.status != Status::Pass && !result.message.empty()) *progress_ << "    " << result.message << "\n";
  progress_->flush();
}

size_t Report::count(Status s) const {
  size_t n = 0;
  for (const auto& r : records_) n += r.result.status == s;
  return n;
}

bool Report::anyFailure() const {
  for (const auto& r : records_)
    if (isFailure(r.result.status)) return true;
  return false;
}

void Report::printSummary(std::ostream& out) const {
  out << "\nStatus                 Cases\n";
  for (Status s : kAllStatuses) {
    char line[64];
    std::snprintf(line, sizeof line, "%-22s %5zu\n", std::string(statusName(s)).c_str(), count(s));
    out << line;
  }
  char line[128];
  std::snprintf(line, sizeof line, "%-22s %5zu  (%.1f s in cases; %zu validation errors)\n", "total",
                records_.size(), totalSeconds_, ValidationLog::get().totalErrors());
  out << line;
  const size_t passed = count(Status::Pass) + count(Status::QualityWarning) + count(Status::CompatibilityWarning);
  const size_t failed = count(Status::Fail) + count(Status::Crash) + count(Status::Timeout);
  out << passed << " passed, " << failed << " failed, " << count(Status::NotSupported) << " skipped\n";
}

void Report::printErrors(std::ostream& out) const {
  ErrorStats all;
  for (const auto& r : records_)
    if (r.result.errors) all.merge(*r.result.errors);
  out << "\nLargest error per field against the reference (all cases)\n";
  char line[160];
  std::snprintf(line, sizeof line, "%-18s %12s %10s %12s %14s %9s\n", "field", "max abs", "max ulps", "tolerance",
                "of tolerance", "samples");
  out << line;
  for (const auto& [name, f] : all.fields()) {
    std::snprintf(line, sizeof line, "%-18s %12.3g %10.1f %12.3g %13.1f%% %9zu\n", name.c_str(), f.maxAbs, f.maxUlps,
                  f.toleranceAtMax, 100 * f.maxRatio, f.samples);
    out << line;
  }
}

bool Report::writeJson(const std::string& path) const {
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& r : records_) {
    nlohmann::json c = {{"name", r.name},
                        {"status", statusName(r.result.status)},
                        {"message", r.result.message},
                        {"seconds", r.seconds}};
    if (r.result.errors) c["errors"] = r.result.errors->json();
    cases.push_back(c);
  }
  nlohmann::json summary = {{"total", records_.size()}, {"seconds", totalSeconds_},
                            {"validation", validation_},
                            {"validation_errors", ValidationLog::get().totalErrors()}};
  for (Status s : kAllStatuses) summary[std::string(statusName(s))] = count(s);
  nlohmann::json doc = {{"device", deviceReportJson(info_)}, {"cases", cases}, {"summary", summary}};
  std::ofstream out(path);
  out << doc.dump(2) << "\n";
  return static_cast<bool>(out);
}

}  // namespace ser

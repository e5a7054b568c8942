// The results of a run: one line per case as it finishes, the summary table, and the JSON document
// (device report, one record per case, summary).
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "framework/core/status.h"
#include "framework/vk/device_info.h"

namespace ser {

struct CaseRecord {
  std::string name;
  Result result;
  double seconds = 0;
};

class Report {
 public:
  Report(const DeviceInfo& info, bool validation, std::ostream* progress = nullptr);

  void add(const std::string& name, const Result& result, double seconds);
  const std::vector<CaseRecord>& records() const { return records_; }
  size_t count(Status s) const;
  bool anyFailure() const;

  // The table of counts per status, then the closing line "N passed, N failed, N skipped" where passed
  // counts Pass and the two warnings, failed counts Fail, Crash and Timeout, skipped counts NotSupported.
  void printSummary(std::ostream& out) const;
  bool writeJson(const std::string& path) const;
  // The measurement table (--measure): per float field, over every case that compared it, the largest
  // error observed, in absolute terms, ULPs and as a share of the tolerance it was held to.
  void printErrors(std::ostream& out) const;

 private:
  const DeviceInfo& info_;
  bool validation_;
  std::ostream* progress_;
  std::vector<CaseRecord> records_;
  double totalSeconds_ = 0;
};

}  // namespace ser

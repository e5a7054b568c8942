// One case's outcome as every report sees it, in both modes (single process and isolated children), and
// its JSON form: the same object goes into the results file (one line per attempt) and into --json.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/status.h"

namespace ser {

struct CaseRecord {
  std::string name;
  Result result;  // status and message; result.errors is set only in the single-process mode
  double seconds = 0;
  std::string output;             // what the process printed during the case (kept for failures)
  nlohmann::json errors;          // ErrorStats::json() of the case, or null
  nlohmann::json images;          // image comparisons (png_image.h: imageComparisonJson), or null
  size_t validationErrors = 0;    // validation messages during the case
  std::vector<Status> retries;    // statuses of the retries, in order (none unless it failed)

  // Some retry ended with another status than the first attempt.
  bool flaky() const;
};

// {"name", "status", "message", "seconds"} plus "output", "errors", "images", "validation_errors",
// "ser_emulation" and "retries" when they hold something.
nlohmann::json recordJson(const CaseRecord& record);
// The inverse for one attempt's record (no "retries"). Throws std::runtime_error naming the bad field.
CaseRecord recordFromJson(const nlohmann::json& j);

// "Fail                 name (0.012 s)" and the message under it: the plain per-case line.
void printCaseLine(std::ostream& out, const CaseRecord& record);

}  // namespace ser

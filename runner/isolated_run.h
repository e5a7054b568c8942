// The isolating mode end to end: resume from a results file, run what is left through the supervisor,
// append every record to the results file as it arrives, retry new failures to tell flakes, and hand
// back the report. Printing the summary and writing reports is the caller's (shared with --merge).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runner/baseline.h"
#include "runner/report.h"
#include "runner/supervisor.h"

namespace ser {

struct IsolatedOptions {
  SupervisorOptions supervisor;
  std::string results;  // --results FILE (truncated), or empty
  std::string resume;   // --resume FILE (continued and appended to), or empty
  int retries = 1;
  bool live = false;    // the live progress line (stdout is a terminal)
};

struct IsolatedOutcome {
  int exitCode = 0;  // non-zero: the run could not be done (no device, unusable results file)
  std::unique_ptr<Report> report;
};

// `selected` in run order. Throws InputError for a malformed or mismatched resume file.
IsolatedOutcome runIsolated(const IsolatedOptions& options, const std::vector<std::string>& selected,
                            const Baseline& baseline);

}  // namespace ser

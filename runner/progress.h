// What a run prints while it goes. On a terminal: failing cases as lines, under them one live line
// (done/total, failures so far, elapsed, estimate of what is left), redrawn in place. Elsewhere (CI logs,
// files): the plain line per case that the single-process mode prints.
#pragma once

#include <chrono>
#include <ostream>

#include "runner/record.h"

namespace ser {

class Progress {
 public:
  Progress(std::ostream& out, bool live, size_t total, size_t alreadyDone);
  void caseEnded(const CaseRecord& record);
  void retryEnded(const CaseRecord& record, int attempt);
  void tick();     // redraws the live line (elapsed time moves on)
  void finish();   // clears the live line

 private:
  void clearLine();
  void drawLine();
  std::ostream& out_;
  bool live_;
  size_t total_, done_, doneAtStart_, failed_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool drawn_ = false;
};

}  // namespace ser

#include "runner/progress.h"

#include <cstdio>

namespace ser {

Progress::Progress(std::ostream& out, bool live, size_t total, size_t alreadyDone)
    : out_(out), live_(live), total_(total), done_(alreadyDone), doneAtStart_(alreadyDone) {}

void Progress::clearLine() {
  if (drawn_) out_ << "\r\x1b[K";
  drawn_ = false;
}

void Progress::drawLine() {
  if (!live_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const size_t doneHere = done_ - doneAtStart_;
  char line[160];
  int n = std::snprintf(line, sizeof line, "[%zu/%zu] %zu failed, %.0f s elapsed", done_, total_, failed_, elapsed);
  if (doneHere > 0 && done_ < total_)
    std::snprintf(line + n, sizeof line - n, ", about %.0f s left", elapsed / doneHere * (total_ - done_));
  out_ << "\r\x1b[K" << line << std::flush;
  drawn_ = true;
}

void Progress::caseEnded(const CaseRecord& r) {
  ++done_;
  failed_ += isFailure(r.result.status);
  if (!live_ || isFailure(r.result.status)) {
    clearLine();
    printCaseLine(out_, r);
  }
  drawLine();
}

void Progress::retryEnded(const CaseRecord& r, int attempt) {
  clearLine();
  out_ << "retry " << attempt << ": ";
  printCaseLine(out_, r);
  drawLine();
}

void Progress::tick() { drawLine(); }

void Progress::finish() {
  clearLine();
  out_.flush();
}

}  // namespace ser

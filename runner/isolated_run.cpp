#include "runner/isolated_run.h"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <map>

#include "runner/exit_codes.h"
#include "runner/input_error.h"
#include "runner/progress.h"
#include "runner/results_file.h"

namespace ser {

namespace {

class Events : public SupervisorEvents {
 public:
  Events(std::optional<RunHeader>& header, const nlohmann::json& selection, ResultsWriter& writer,
         std::vector<CaseRecord>& records, Progress& progress)
      : header_(header), selection_(selection), writer_(writer), records_(records), progress_(progress) {
    for (size_t i = 0; i < records_.size(); ++i) index_[records_[i].name] = i;
  }

  int attempt = 0;
  bool writeFailed = false;

  void device(const nlohmann::json& m) override {
    if (header_) return;
    header_ = RunHeader{m.value("device", nlohmann::json::object()), m.value("text", ""), m.value("validation", false),
                        selection_};
    progress_.finish();
    std::cout << header_->deviceText << "\n" << std::flush;
    if (writer_.isOpen() && !writer_.writeHeader(*header_)) writeFailed = true;
  }

  void finished(CaseRecord r) override {
    if (writer_.isOpen() && !writer_.writeAttempt(r, attempt)) writeFailed = true;
    if (attempt == 0) {
      progress_.caseEnded(r);
      index_[r.name] = records_.size();
      records_.push_back(std::move(r));
    } else {
      progress_.retryEnded(r, attempt);
      records_[index_.at(r.name)].retries.push_back(r.result.status);
    }
  }

  void tick() override { progress_.tick(); }

 private:
  std::optional<RunHeader>& header_;
  const nlohmann::json& selection_;
  ResultsWriter& writer_;
  std::vector<CaseRecord>& records_;
  Progress& progress_;
  std::map<std::string, size_t> index_;
};

}  // namespace

IsolatedOutcome runIsolated(const IsolatedOptions& options, const std::vector<std::string>& selected,
                            const Baseline& baseline) {
  const auto t0 = std::chrono::steady_clock::now();
  const nlohmann::json selection = selectionJson(selected);
  ResultsFile prior;
  if (!options.resume.empty()) {
    prior = readResultsFile(options.resume);
    if (prior.warning) std::cerr << "ser-suite: warning: " << *prior.warning << "\n";
    if (prior.header && prior.header->selection != selection)
      throwInputError(options.resume, 1,
                      "the run it holds selected " + prior.header->selection.dump() + ", this one selects " +
                          selection.dump() + ": give the same --filter, --caselist, --skips and --shard");
  }
  IsolatedOutcome outcome;
  ResultsWriter writer;
  const std::string& path = options.resume.empty() ? options.results : options.resume;
  if (!path.empty() && !writer.open(path, options.resume.empty() ? std::nullopt : std::optional(prior.completeBytes))) {
    std::cerr << "ser-suite: error: cannot write " << path << "\n";
    outcome.exitCode = kExitBadInput;
    return outcome;
  }

  std::optional<RunHeader> header = prior.header;
  std::vector<CaseRecord> records = std::move(prior.records);
  std::map<std::string, bool> done;
  for (const auto& r : records) done[r.name] = true;
  std::vector<std::string> todo;
  for (const auto& name : selected)
    if (!done.count(name)) todo.push_back(name);
  if (header) {
    std::cout << header->deviceText << "\n";
    std::cout << "resuming " << options.resume << ": " << records.size() << " of " << selected.size()
              << " cases already done\n" << std::flush;
  }

  Progress progress(std::cout, options.live, selected.size(), records.size());
  Events events(header, selection, writer, records, progress);
  if (auto noDevice = supervise(options.supervisor, todo, 0, events)) {
    progress.finish();
    std::cerr << *noDevice;
    outcome.exitCode = kExitNoDevice;
    return outcome;
  }
  // Retries: each new failure again, up to `retries` times, until an attempt disagrees (then it is a flake).
  for (int attempt = 1; attempt <= options.retries; ++attempt) {
    std::vector<std::string> again;
    for (const auto& r : records)
      if (needsRetry(baseline, r) && !r.flaky() && r.retries.size() == static_cast<size_t>(attempt - 1))
        again.push_back(r.name);
    if (again.empty()) continue;
    events.attempt = attempt;
    (void)supervise(options.supervisor, again, attempt, events);
  }
  progress.finish();
  if (events.writeFailed) {
    std::cerr << "ser-suite: error: cannot write " << path << "\n";
    outcome.exitCode = kExitBadInput;
  }

  outcome.report = std::make_unique<Report>(header ? header->device : nlohmann::json::object(),
                                            header && header->validation);
  size_t validationErrors = 0;
  for (auto& r : records) {
    validationErrors += r.validationErrors;
    outcome.report->add(std::move(r));
  }
  outcome.report->setValidationErrors(validationErrors);
  outcome.report->setWallSeconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return outcome;
}

}  // namespace ser

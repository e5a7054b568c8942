#include "tools/mutate/run.h"

#include <algorithm>
#include <iostream>

#include "framework/core/filter.h"
#include "runner/exit_codes.h"
#include "runner/stop_signal.h"
#include "tools/mutate/candidates.h"
#include "tools/mutate/discovery.h"
#include "tools/mutate/mutant_job.h"
#include "tools/mutate/workers.h"

namespace ser::mutation {

namespace {

bool stopping() { return stopSignal() != 0; }

// The order in which a mutant's cases run: smallest tier first; within a tier, recent killers first.
class CaseOrder {
 public:
  explicit CaseOrder(const Discovery& d) : d_(d), order_(d.cases.size()) {
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    byTier();
  }
  const std::vector<size_t>& cases() const { return order_; }
  void killed(const std::string& killer) {
    const auto it = std::find_if(order_.begin(), order_.end(), [&](size_t c) { return d_.cases[c]->name == killer; });
    if (it != order_.end()) std::rotate(order_.begin(), it, it + 1);
    byTier();
  }

 private:
  void byTier() {
    std::stable_sort(order_.begin(), order_.end(),
                     [&](size_t a, size_t b) { return d_.cases[a]->tier < d_.cases[b]->tier; });
  }
  const Discovery& d_;
  std::vector<size_t> order_;
};

}  // namespace

double RunRecord::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::optional<int> runMutants(const Options& o, const std::vector<const Case*>& selected, RunRecord& record) {
  const WorkerDevice device{o.validation, o.serEmulation, o.device};
  record.device = deviceName(device, o.timeout);

  const Discovery d = discover(selected, o.jobs, o.timeout, device);
  std::cout << "ser-mutate on " << record.device << (o.serEmulation == "off" ? "" : ", SER emulation " + o.serEmulation) << ", tier " << tierName(record.tier) << ", cases '" << o.filter
            << "', modules '" << o.modules << "', " << o.jobs << " worker(s)\n";
  for (const std::string& c : d.leftOut) std::cout << "  left out: " << c << "\n";
  std::cout << d.cases.size() << " cases pass unmutated, using " << d.modules.size() << " modules (discovery "
            << static_cast<int>(record.seconds() + 0.5) << " s)\n";
  if (d.cases.empty()) {
    std::cerr << "ser-mutate: no selected case passes unmutated: nothing can kill a mutant\n";
    return kExitNoMatch;
  }
  record.cases = d.cases.size();
  record.modulesUsed = d.modules.size();

  ValidMutants mutants(d, candidates(d, CaseFilter(o.modules), o.operatorPatterns(), o.seed), o.from);
  record.candidates = mutants.candidateCount();
  record.from = mutants.examined();
  if (o.list) {
    while (mutants.next()) std::cout << mutants.mutants().back().key() << "\n";
    std::cout << mutants.mutants().size() << " mutants (" << mutants.invalid()
              << " more rejected by spirv-val), in the order of seed " << o.seed << "\n";
    return kExitOk;
  }
  std::cout << mutants.candidateCount() << " candidate mutants (operator sites; spirv-val rejects some as they come), seed "
            << o.seed << "\n";

  CaseOrder order(d);
  size_t finished = 0;
  const auto recordEnd = [&](const JobEnd& e, bool rerun) {
    Mutant& m = mutants.mutants()[mutantIndex(e)];
    readOutcome(e, d, m);
    if (!m.killer.empty() && !o.keepGoing && m.killer.front() != '(') order.killed(m.killer);  // for the next mutants
    std::cout << "[" << (rerun ? "rerun" : std::to_string(++finished)) << "] " << m.outcome << "  " << m.id()
              << (m.killer.empty() ? "" : "  by " + m.killer + " (" + m.message.substr(0, 60) + ")") << "\n";
    std::cout.flush();
  };
  // Workers are forked before the mutants are handed out: a job names its mutant in full.
  const auto makeRunner = [&] { return mutantRunner(d, device, o.keepGoing); };
  bool stoppedEarly = false;  // by --max-mutants or --seconds: a sample
  runWorkers(
      {o.jobs, static_cast<double>(o.timeout)}, makeRunner,
      [&]() -> std::optional<std::string> {
        if ((o.maxMutants && mutants.mutants().size() >= o.maxMutants) || (o.seconds && record.seconds() >= o.seconds)) {
          stoppedEarly = !mutants.exhausted();
          return std::nullopt;
        }
        if (!mutants.next()) return std::nullopt;
        const size_t index = mutants.mutants().size() - 1;
        return mutantJob(index, mutants.mutants()[index], d, order.cases());
      },
      [&](const JobEnd& e) { recordEnd(e, false); }, stopping);

  std::vector<size_t> recheck;
  for (size_t i = 0; i < mutants.mutants().size(); ++i) {
    const Mutant& m = mutants.mutants()[i];
    if (o.jobs > 1 && m.outcome == "killed" && m.message.rfind("Timeout", 0) == 0) recheck.push_back(i);
  }
  if (!recheck.empty() && !stopping()) {
    std::cout << recheck.size() << " Timeout kill(s) with " << o.jobs << " workers: each runs again alone\n";
    size_t next = 0;
    runWorkers(
        {1, static_cast<double>(o.timeout)}, makeRunner,
        [&]() -> std::optional<std::string> {
          if (next == recheck.size()) return std::nullopt;
          const size_t index = recheck[next++];
          return mutantJob(index, mutants.mutants()[index], d, order.cases());
        },
        [&](const JobEnd& e) { recordEnd(e, true); }, stopping);
  }
  record.examined = mutants.examined();
  record.invalid = mutants.invalid();
  record.sampled = o.from > 0 || stoppedEarly || (stopping() && !mutants.exhausted());
  record.mutants = std::move(mutants.mutants());
  return std::nullopt;
}

}  // namespace ser::mutation

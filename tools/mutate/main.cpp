// ser-mutate: the suite's mutation score. Each mutant is one fault in one SPIR-V module (mutator.h); the
// cases that use that module run against it, and the mutant is killed when one of them, passing on the
// unmutated modules, fails (Fail, Crash, Timeout). Survivors are holes in the suite or equivalent mutants.
// Operators whose mutants are all equivalent by specification (Operator::equivalentBySpec: hint.bits) still
// run, but are scored as equivalent; a kill of one is reported as a finding (and fails --expect-all-killed).
//
// The command line: options.h; the cases: ser-suite's selection (runner/selection.h); a run: run.h (with
// discovery.h, candidates.h, mutant_job.h, workers.h); the scores: score.h, printed and written by
// report.h; --rescore: rescore.h. Exit statuses: ser-suite's (runner/exit_codes.h).
#include <iostream>

#include "framework/core/case.h"
#include "framework/vk/instance.h"
#include "runner/baseline.h"
#include "runner/exit_codes.h"
#include "runner/selection.h"
#include "runner/stop_signal.h"
#include "tools/mutate/options.h"
#include "tools/mutate/report.h"
#include "tools/mutate/rescore.h"
#include "tools/mutate/run.h"

int main(int argc, char** argv) {
  using namespace ser::mutation;
  Options o;
  if (const auto status = parseOptions(argc, argv, o)) return *status;
  RunRecord record;
  // SIGTERM or SIGINT (a job's time limit): the mutants running end, no other starts, and the scores of
  // those that ran are printed and written.
  ser::installStopHandlers();
  try {
    const Equivalents equivalent = o.equivalentFile.empty() ? Equivalents() : Equivalents(o.equivalentFile);
    if (!o.rescoreFiles.empty()) return rescore(o, equivalent);
    // The cases as ser-suite selects them; the tier also bounds them by ser::tierOf.
    const ser::SelectionFlags flags{o.filter, "", o.caselists, o.tier, o.tierGiven, "", ""};
    const ser::Selection selection = ser::selectCases(flags, ser::Baseline(), ser::allCases());
    if (selection.cases.empty()) {
      std::cerr << "ser-mutate: " << ser::noMatchMessage(flags, selection.tier) << " (" << ser::allCases().size()
                << " cases exist; ser-suite --list shows them)\n";
      return ser::kExitNoMatch;
    }
    record.tier = selection.tier;
    if (const auto status = runMutants(o, selection.cases, record)) return *status;
    return reportRun(o, record, equivalent);
  } catch (const ser::NoDeviceError& e) {
    std::cerr << "ser-mutate: no Vulkan device: " << e.what() << "\n";
    return ser::kExitNoDevice;
  } catch (const std::exception& e) {
    std::cerr << "ser-mutate: error: " << e.what() << "\n";
    return ser::stopSignal() ? 128 + ser::stopSignal() : ser::kExitBadInput;
  }
}

// A mutation run (README, "Mutation testing"):
//   1. The device, from one worker: no device is exit 3 before anything else runs.
//   2. Discovery (discovery.h): the selected cases run once unmutated; those that do not pass cannot kill
//      and are left out.
//   3. The candidates (candidates.h) in their seeded order, each valid one a job of the workers
//      (mutant_job.h): its module's cases, smallest tier first and, within a tier, those that killed
//      earlier mutants first, until one kills it. A run stopped early (--max-mutants, --seconds, SIGTERM)
//      has therefore scored a uniform sample of the mutants.
//   4. With several workers a Timeout may be a neighbour's doing: each such kill is run again alone.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "framework/core/case.h"
#include "framework/core/tier.h"
#include "tools/mutate/options.h"
#include "tools/mutate/score.h"

namespace ser::mutation {

// What a run measured, for its report (report.h).
struct RunRecord {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::string device;
  Tier tier = Tier::Default;         // the cases' tier
  size_t cases = 0, modulesUsed = 0;  // passing unmutated, and the modules they use
  std::vector<Mutant> mutants;        // the valid mutants handed out, in order, with their outcomes
  size_t candidates = 0, from = 0, examined = 0, invalid = 0;
  bool sampled = false;  // a part (--from) or a stopped run: a random sample of the candidates
  double seconds() const;
};

// Runs `selected` (in tier `tier`) against every mutant, printing progress; the outcomes go to `record`.
// Returns an exit status when the run ends before it can be scored (--list: 0 after the list; no case
// passing unmutated: kExitNoMatch). Throws NoDeviceError when there is no device.
std::optional<int> runMutants(const Options& options, const std::vector<const Case*>& selected, RunRecord& record);

}  // namespace ser::mutation

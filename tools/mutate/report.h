// ser-mutate's report: the scores (score.h) printed with the overall score's 95% interval, how the run
// ended, and the --json file; for a run (run.h) and for --rescore (rescore.h).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tools/mutate/options.h"
#include "tools/mutate/run.h"
#include "tools/mutate/score.h"

namespace ser::mutation {

// The 95% interval of the overall score: killed of the scored (killed + survived).
Interval overallInterval(const Scores& scores);

// Throws std::runtime_error "cannot write PATH" when the file cannot be written whole.
void writeJsonFile(const std::string& path, const nlohmann::json& j);

// Scores `record`'s mutants, prints them and how the run ended, writes --json. Returns the exit status:
// 128 + the signal that stopped the run; with --expect-all-killed, kExitFailures unless the run was
// complete, every survivor explained and no equivalent mutant killed; else 0.
int reportRun(const Options& options, const RunRecord& record, const Equivalents& equivalent);

}  // namespace ser::mutation

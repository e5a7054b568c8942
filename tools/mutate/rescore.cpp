#include "tools/mutate/rescore.h"

#include <cstdio>
#include <iostream>

#include "runner/exit_codes.h"
#include "tools/mutate/report.h"

namespace ser::mutation {

int rescore(const Options& o, const Equivalents& equivalent) {
  const RecordedRuns runs = loadRuns(o.rescoreFiles);
  const nlohmann::json& first = runs.first;
  const Tier tier = parseTier(first.value("tier", "full")).value_or(Tier::Full);
  const Scores scores = score(runs.mutants, equivalent, tier);
  std::cout << "ser-mutate: " << o.rescoreFiles.size() << " run file(s) (" << first.value("device", "?") << ", "
            << runs.mutants.size() << " mutants) rescored with "
            << (equivalent.path().empty() ? "no rules" : equivalent.path()) << "\n";
  printScores(std::cout, scores, equivalent);
  const Interval ci = overallInterval(scores);
  char line[200];
  std::snprintf(line, sizeof line, "overall score %.1f%%, 95%% interval %.1f%% to %.1f%%%s\n", scores.total.percent(),
                ci.low, ci.high,
                runs.complete ? " (every candidate: the score itself)" : " (a random sample of the run's candidates)");
  std::cout << line;
  if (!o.json.empty()) {
    nlohmann::json j = scoresJson(runs.mutants, scores, equivalent);
    for (const char* key : {"device", "tier", "filter", "modules", "operators", "cases", "modules_used", "candidates", "seed"})
      if (first.contains(key)) j[key] = first[key];
    j["examined"] = runs.examined;
    j["sampled"] = !runs.complete;
    j["score_interval95"] = {ci.low, ci.high};
    j["rescored_from"] = o.rescoreFiles;
    writeJsonFile(o.json, j);
  }
  return kExitOk;
}

}  // namespace ser::mutation

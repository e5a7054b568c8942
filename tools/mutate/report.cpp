#include "tools/mutate/report.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "runner/exit_codes.h"
#include "runner/stop_signal.h"

namespace ser::mutation {

Interval overallInterval(const Scores& scores) {
  return wilson95(scores.total.killed, scores.total.killed + scores.total.survived);
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

int reportRun(const Options& o, const RunRecord& r, const Equivalents& equivalent) {
  const Scores scores = score(r.mutants, equivalent, r.tier);
  printScores(std::cout, scores, equivalent);
  const Interval ci = overallInterval(scores);
  if (r.sampled) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "a random sample (seed %llu): %zu of the %zu candidate sites examined, %zu valid mutants run; "
                  "overall score %.1f%%, 95%% interval %.1f%% to %.1f%%\n",
                  static_cast<unsigned long long>(o.seed), r.examined, r.candidates, r.mutants.size(),
                  scores.total.percent(), ci.low, ci.high);
    std::cout << line;
  }
  const int sig = stopSignal();
  if (sig)
    std::cout << "stopped by signal " << sig << ": " << r.candidates - r.examined << " of the " << r.candidates
              << " candidate sites not examined (the scores above are of the " << r.mutants.size()
              << " mutants that ran)\n";
  std::cout << r.mutants.size() << " mutants, " << r.cases << " cases, " << r.invalid << " invalid, "
            << static_cast<int>(r.seconds() + 0.5) << " s\n";

  if (!o.json.empty()) {
    nlohmann::json j = scoresJson(r.mutants, scores, equivalent);
    j["device"] = r.device;
    j["ser_emulation"] = o.serEmulation;
    j["tier"] = tierName(r.tier);
    j["filter"] = o.filter;
    j["modules"] = o.modules;
    j["operators"] = o.operators;
    j["cases"] = r.cases;
    j["modules_used"] = r.modulesUsed;
    j["candidates"] = r.candidates;
    j["from"] = r.from;
    j["examined"] = r.examined;
    j["invalid_mutants"] = r.invalid;
    j["seed"] = o.seed;
    j["jobs"] = o.jobs;
    j["sampled"] = r.sampled;
    j["score_interval95"] = {ci.low, ci.high};
    j["seconds"] = r.seconds();
    writeJsonFile(o.json, j);
  }
  if (sig) return 128 + sig;
  const bool ok = scores.complete && scores.explained && scores.findings.empty() && !r.sampled;
  return o.expectKilled && !ok ? kExitFailures : kExitOk;
}

}  // namespace ser::mutation

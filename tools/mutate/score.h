// ser-mutate's scores: killed / (killed + survived) per operator family, overall and per tier of the killing
// cases, with equivalent mutants aside; for a sampled run (mutants run in a seeded random order, stopped by
// a count, a time limit or a signal) with the 95% interval the sample gives the overall score.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/core/tier.h"
#include "tools/mutate/mutator.h"

namespace ser::mutation {

struct Mutant {
  std::string module;
  const Operator* op = nullptr;
  size_t site = 0;
  std::string outcome;          // killed, survived, not_exercised (no case compiled it), not_run (stopped)
  std::string killer, message;  // the case that killed it and the first line of its message
  // A survivor some case judged at a warning's strength (CompatibilityWarning, QualityWarning: its source is D3D12,
  // a reading or a quality, not a normative text), and that case's status and first line: seen, not a kill.
  std::string warnedBy, warning;
  Tier killerTier = Tier::Full;  // the killer's tier: cases run smallest tier first
  std::string function, what;    // describeSite
  std::string id() const { return module + "|" + op->id() + "|" + std::to_string(site); }
  // What equivalence rules match: "ID @FUNCTION =WHAT".
  std::string key() const { return id() + " @" + function + " =" + what; }
};

// Known survivors (--equivalent FILE): "ENTRY  # why" per line; '#' lines and blank lines are comments.
//   An ENTRY without '*' is one mutant's id: it must survive, unless its reason starts with "either" (its
//   outcome depends on undefined reads); a kill is reported as a finding.
//   An ENTRY with '*' is a rule, a pattern over the mutant's key() (or its id): every mutant it matches may
//   survive for that reason (a class of equivalent mutants: "*|float.ulp:4ulp|* @* =GetWorldToObject*" for a
//   value checked against a tolerance wider than 4 ULPs); a killed one is no finding.
class Equivalents {
 public:
  Equivalents() = default;
  explicit Equivalents(const std::string& path);  // throws when unreadable
  // Why the mutant may survive, or nullptr.
  const std::string* why(const Mutant& m) const;
  // Whether it is listed by its id (and so must survive).
  bool listed(const Mutant& m) const { return ids_.count(m.id()) > 0; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::string> ids_;
  std::vector<std::pair<std::string, std::string>> rules_;
};

// The tier of a mutant's killer: its case's, or smoke for "(before any case)" (the mutant ended its worker
// before the first case, which every tier would see).
Tier killerTierOf(const std::string& killer);

struct Score {
  size_t killed = 0, survived = 0, equivalent = 0, unexercised = 0;
  double percent() const { return killed + survived ? 100.0 * killed / (killed + survived) : 100.0; }
};

// Wilson score interval, 95%: where the score of all mutants lies, given `killed` of `n` sampled ones.
struct Interval {
  double low, high;  // percent
};
Interval wilson95(size_t killed, size_t n);

struct Scores {
  std::map<std::string, Score> families;
  Score total;
  std::map<Tier, size_t> killedByTier;  // of the scored mutants, those a case of this tier or smaller kills
  std::vector<const Mutant*> survivors;
  std::vector<std::string> findings;  // kills of mutants declared or specified equivalent
  bool complete = true;               // every mutant ran and was exercised
  bool explained = true;              // every survivor is equivalent (declared or by specification)
};

Scores score(const std::vector<Mutant>& mutants, const Equivalents& equivalent, Tier caseTier);

// Recorded runs (--json files) read back, for --rescore: one run, or the parts of one run continued with
// --from (same seed, candidates, tier, filters). Throws on an unreadable or malformed file, parts of
// different runs, or a mutant in two parts.
struct RecordedRuns {
  std::vector<Mutant> mutants;
  nlohmann::json first;   // the first file, for its run-level fields
  size_t examined = 0;    // candidates covered from 0 without a gap
  bool complete = false;  // every candidate covered: the score is not a sample
};
RecordedRuns loadRuns(const std::vector<std::string>& paths);

// The tables ser-mutate prints.
void printScores(std::ostream& out, const Scores& s, const Equivalents& equivalent);

// Each mutant and the scores, for --json.
nlohmann::json scoresJson(const std::vector<Mutant>& mutants, const Scores& s, const Equivalents& equivalent);

}  // namespace ser::mutation

// ser-mutate's candidates: every (module, operator, site) of the modules the passing cases use, in a
// random order fixed by --seed, so that a run stopped early has scored a uniform sample; each is checked
// with spirv-val as it is handed out (a list of 10^4 mutated modules would not fit), and those it rejects
// (an object-space built-in in a miss shader, say) are counted, not run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "framework/core/filter.h"
#include "tools/mutate/discovery.h"
#include "tools/mutate/score.h"

namespace ser::mutation {

// Fisher-Yates on mt19937_64, whose output the standard fixes (std::shuffle's algorithm it does not).
std::vector<Mutant> candidates(const Discovery& d, const CaseFilter& moduleFilter,
                               const std::vector<std::string>& operatorPatterns, uint64_t seed);

class ValidMutants {
 public:
  // Hands out `candidates` from index `from` on (--from: a run continued in parts).
  ValidMutants(const Discovery& d, std::vector<Mutant> candidates, size_t from);

  // The next valid mutant's SPIR-V, the mutant appended to mutants() with its site described; or nothing.
  std::optional<std::vector<uint32_t>> next();

  const std::vector<Mutant>& mutants() const { return mutants_; }
  std::vector<Mutant>& mutants() { return mutants_; }
  size_t candidateCount() const { return candidates_.size(); }
  size_t examined() const { return examined_; }  // candidates looked at, from the start of the order
  size_t invalid() const { return invalid_; }
  bool exhausted() const { return examined_ == candidates_.size(); }

 private:
  const Discovery& d_;
  std::vector<Mutant> candidates_;
  size_t examined_, invalid_ = 0;
  std::vector<Mutant> mutants_;  // the valid ones handed out, in order
};

}  // namespace ser::mutation

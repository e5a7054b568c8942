#include "framework/reference/outcome.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ser {
namespace {

// An infinite t error (a grazing triangle, ERROR_ANALYSIS.md s. 3.1: any t is acceptable, and a triangle
// exactly in the ray's plane has t = inf) may precede and follow anything; written out because
// inf - inf is NaN, which would make such a candidate precede nothing, not even itself.
bool mayPrecede(const Candidate& c, const Candidate& d) {
  if (std::isinf(c.tError) || std::isinf(d.tError)) return true;
  return c.record.t - c.tError <= d.record.t + d.tError;
}

// Indices into `present` of every possible result.
std::vector<size_t> possibleResults(const std::vector<const Candidate*>& present, uint32_t rayFlags) {
  std::vector<size_t> out;
  if (rayFlags & kRayTerminateOnFirstHit) {
    for (size_t i = 0; i < present.size(); ++i) out.push_back(i);
    return out;
  }
  const bool anyTerminates = std::any_of(present.begin(), present.end(),
                                         [](const Candidate* c) { return c->verdict == Verdict::Terminates; });
  for (size_t i = 0; i < present.size(); ++i) {
    const Candidate& c = *present[i];
    bool possible;
    if (anyTerminates) {
      possible = c.verdict == Verdict::Terminates ||
                 std::any_of(present.begin(), present.end(), [&](const Candidate* t) {
                   return t->verdict == Verdict::Terminates && mayPrecede(c, *t);
                 });
    } else {
      possible = std::all_of(present.begin(), present.end(), [&](const Candidate* d) { return mayPrecede(c, *d); });
    }
    if (possible) out.push_back(i);
  }
  return out;
}

void addUnique(std::vector<HitRecord>& list, const HitRecord& r) {
  for (const HitRecord& x : list)
    if (sameOutcome(x, r)) return;
  list.push_back(r);
}

}  // namespace

bool sameOutcome(const HitRecord& a, const HitRecord& b) {
  if (a.hit != b.hit) return false;
  if (!a.hit) return a.missIndex == b.missIndex;
  return a.instanceIndex == b.instanceIndex && a.geometryIndex == b.geometryIndex &&
         a.primitiveIndex == b.primitiveIndex && a.hitKind == b.hitKind;
}

RayOutcome resolveOutcome(const std::vector<Site>& sites, const std::vector<SharedEdge>& sharedEdges,
                          uint32_t rayFlags, const HitRecord& miss) {
  RayOutcome outcome;

  // Primary: exact choices, closest exact t, first site on ties.
  const Candidate* primary = nullptr;
  for (const Site& s : sites) {
    if (s.exact < 0) continue;
    const Candidate& c = s.alternatives[size_t(s.exact)];
    if (c.verdict == Verdict::Dropped) continue;
    if (!primary || c.record.t < primary->record.t) primary = &c;
  }
  outcome.acceptable.push_back(primary ? primary->record : miss);

  // Every combination of choices: choice k < alternatives.size() picks that alternative, k == size is absent.
  std::vector<size_t> choiceCount(sites.size());
  uint64_t combinations = 1;
  for (size_t i = 0; i < sites.size(); ++i) {
    choiceCount[i] = sites[i].alternatives.size() + (sites[i].mayBeAbsent ? 1 : 0);
    combinations *= std::max<size_t>(choiceCount[i], 1);
    if (combinations > 65536)
      throw std::runtime_error("ray is within the error bound of too many decisions to enumerate its outcomes");
  }
  std::vector<size_t> choice(sites.size(), 0);
  std::vector<const Candidate*> present;
  bool tieDoubt = false, terminateDoubt = false;
  for (uint64_t n = 0; n < combinations; ++n) {
    uint64_t rest = n;
    for (size_t i = 0; i < sites.size(); ++i) {
      const size_t count = std::max<size_t>(choiceCount[i], 1);
      choice[i] = size_t(rest % count);
      rest /= count;
    }
    const auto absent = [&](size_t i) { return choice[i] >= sites[i].alternatives.size(); };
    const bool leaks = std::any_of(sharedEdges.begin(), sharedEdges.end(),
                                   [&](const SharedEdge& e) { return absent(e.first) && absent(e.second); });
    std::vector<HitRecord>& into = leaks ? outcome.watertightnessViolations : outcome.acceptable;
    present.clear();
    for (size_t i = 0; i < sites.size(); ++i) {
      if (absent(i)) continue;
      const Candidate& c = sites[i].alternatives[choice[i]];
      if (c.verdict != Verdict::Dropped) present.push_back(&c);
    }
    if (present.empty()) {
      addUnique(into, miss);
      continue;
    }
    const std::vector<size_t> results = possibleResults(present, rayFlags);
    if (results.size() > 1) {
      const bool terminates = std::any_of(present.begin(), present.end(),
                                          [](const Candidate* c) { return c->verdict == Verdict::Terminates; });
      (terminates ? terminateDoubt : tieDoubt) = true;
    }
    for (size_t i : results) addUnique(into, present[i]->record);
  }
  // What some other combination allows is no violation.
  std::erase_if(outcome.watertightnessViolations, [&](const HitRecord& v) {
    return std::any_of(outcome.acceptable.begin(), outcome.acceptable.end(),
                       [&](const HitRecord& a) { return sameOutcome(a, v); });
  });

  if (outcome.acceptable.size() > 1) {
    std::string why;
    const auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
    for (const Site& s : sites)
      if (!s.doubt.empty()) add(s.doubt);
    if (rayFlags & kRayTerminateOnFirstHit) {
      if (tieDoubt || terminateDoubt) add("TerminateOnFirstHit: any confirmed candidate may be the first");
    } else {
      if (terminateDoubt) add("terminating any-hit: traversal order decides which candidate is committed");
      if (tieDoubt) add("candidates within their t error of each other (or at equal t)");
    }
    outcome.ambiguity = why;
  }
  return outcome;
}

}  // namespace ser

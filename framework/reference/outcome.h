// From intersection candidates, some of them uncertain, to the set of outcomes a conformant implementation
// may return (Ray Closest Hit Determination, Ray Result Determination).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/reference/flags.h"
#include "framework/reference/hit_record.h"

namespace ser {

// One way a primitive can produce a confirmed-or-dropped candidate.
struct Candidate {
  HitRecord record;
  double tError = 0;  // bound on |t_float - record.t|
  Verdict verdict = Verdict::Accepted;
};

// One primitive's contribution. Float precision may leave several possibilities: exactly one alternative
// happens, or (mayBeAbsent) none does. A site with one alternative and !mayBeAbsent is certain.
struct Site {
  std::vector<Candidate> alternatives;
  bool mayBeAbsent = false;
  int exact = -1;      // the alternative exact arithmetic picks; -1: absent
  std::string doubt;   // why it is uncertain; empty when certain
};

// Watertightness (raytraversal.adoc, "Watertightness"): two triangles of one instance sharing an edge, facing
// the same way as seen by the ray, with the ray within the bound of that edge only: float error may move
// the ray to either side, and a watertight implementation (evaluating the shared edge function identically
// for both) never makes both miss. The spec only says "should", so combinations with both absent go to
// RayOutcome::watertightnessViolations, not to acceptable. (Triangles facing opposite ways meet at a
// silhouette edge: there the same consistent evaluation gives both or neither, so no pair is formed.)
struct SharedEdge {
  size_t first, second;  // site indices
};

// Every outcome, for the ray flags (only TerminateOnFirstHit matters here) and the ray's miss record.
//
// Rules, for each combination of the sites' choices (a combination with both sites of a SharedEdge absent
// is impossible), over the present candidates whose verdict is not Dropped ("c may precede d" means
// t_c - tError_c <= t_d + tError_d; at equal t either may win: "If t = tmax, the candidate may be set as the
// current closest hit or dropped"):
//  - TerminateOnFirstHit: traversal order is unspecified and the first confirmed hit ends the ray before
//    tMax ever shrinks, so every present candidate is possible.
//  - some candidate terminates: each terminating candidate T is possible (reached first). So is an accepted
//    A that may precede some T: A is committed, then T's any-hit runs (operations on different candidates
//    are unordered, so T may have passed candidate determination before tMax shrank to t_A) and ends
//    traversal; T itself is then dropped by closest-hit determination (t_T > tmax) and A is the result.
//  - otherwise: every candidate that may precede all the others (the closest hit).
//  - nothing present: the miss.
// Combinations in which both sites of a SharedEdge are absent produce RayOutcome::watertightnessViolations.
// The primary outcome (acceptable[0]) is the exact-arithmetic closest hit of the exact choices.
// Throws std::runtime_error beyond 65536 combinations (a ray that close to that many boundaries is a
// scene bug, not a test).
RayOutcome resolveOutcome(const std::vector<Site>& sites, const std::vector<SharedEdge>& sharedEdges,
                          uint32_t rayFlags, const HitRecord& miss);

// Same outcome (hit/miss, instance, geometry, primitive, hit kind): what the enumeration de-duplicates on.
bool sameOutcome(const HitRecord& a, const HitRecord& b);

}  // namespace ser

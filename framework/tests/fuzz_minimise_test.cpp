// The minimiser's edits keep programs well formed (renumbered positions, each trace's rays kept, every
// candidate encodable and walkable) and its greedy loop reaches a small program for a predicate that needs
// one statement; the program text round-trips exactly and refuses malformed input with its line.
#include <gtest/gtest.h>

#include <functional>

#include "framework/fuzz/bytecode.h"
#include "framework/fuzz/minimise.h"
#include "framework/fuzz/program.h"
#include "framework/fuzz/program_text.h"
#include "framework/fuzz/scene.h"
#include "shaders/fuzz.h"

namespace ser::fuzz {
namespace {

bool sameRay(const Ray& a, const Ray& b) {
  return a.origin == b.origin && a.direction == b.direction && a.tMin == b.tMin && a.tMax == b.tMax &&
         a.flags == b.flags && a.cullMask == b.cullMask && a.sbtOffset == b.sbtOffset && a.sbtStride == b.sbtStride &&
         a.missIndex == b.missIndex;
}

bool sameStmts(const std::vector<Stmt>& a, const std::vector<Stmt>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const Stmt &x = a[i], &y = b[i];
    if (x.op != y.op || x.object != y.object || x.payload != y.payload || x.getter != y.getter || x.reorder != y.reorder ||
        x.hint != y.hint || x.hintValue != y.hintValue || x.bits != y.bits || x.value != y.value || x.literal != y.literal ||
        x.ray != y.ray || x.word != y.word || x.cond != y.cond || x.condA != y.condA || x.condB != y.condB ||
        x.count != y.count || x.divergentCount != y.divergentCount || x.bodyRays != y.bodyRays || x.bodyWords != y.bodyWords ||
        !sameRay(x.args, y.args) || !sameStmts(x.body, y.body) || !sameStmts(x.orElse, y.orElse))
      return false;
  }
  return true;
}

bool samePrograms(const Program& a, const Program& b) {
  if (a.raysPerLane != b.raysPerLane || a.wordsPerLane != b.wordsPerLane || a.rays.size() != b.rays.size() ||
      a.objects != b.objects || a.control != b.control || a.payloadInit != b.payloadInit || a.traceInit != b.traceInit ||
      a.seed != b.seed || a.skipsPrimitives != b.skipsPrimitives)
    return false;
  if (a.hits.size() != b.hits.size()) return false;
  for (size_t i = 0; i < a.rays.size(); ++i)
    if (!sameRay(a.rays[i], b.rays[i])) return false;
  for (size_t i = 0; i < a.hits.size(); ++i) {
    const FuzzHitInput &x = a.hits[i], &y = b.hits[i];
    if (x.valid != y.valid || (x.valid && (x.instanceId != y.instanceId || x.primitiveId != y.primitiveId ||
                                           x.geometryIndex != y.geometryIndex || x.hitKind != y.hitKind || x.t != y.t ||
                                           x.attributes != y.attributes || x.sbtRecordIndex != y.sbtRecordIndex)))
      return false;
  }
  return sameStmts(a.body, b.body);
}

TEST(FuzzMinimise, RenumberingAFreshProgramChangesNothing) {
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const Program p = generate(seed);
    EXPECT_TRUE(samePrograms(renumber(p), p)) << seed;
  }
}

// The rays each trace-like statement reads, per lane, by the walk of the encoded program (iteration order).
std::vector<std::vector<Ray>> raysRead(const Program& p) {
  std::vector<std::vector<Ray>> out(kFuzzLanes);
  const std::vector<uint32_t> code = encode(p, Dialect::Ext);
  for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
    const auto at = [&](uint32_t slot) { return p.rays[size_t(lane) * std::max(p.raysPerLane, 1u) + slot]; };
    for (const Step& s : walkEncoded(code, Dialect::Ext, p.control, lane, [&](uint32_t slot) { return referenceOutcome(at(slot)).hit; }))
      if (s.ray != 0xFFFFFFFFu) out[lane].push_back(at(s.ray));
  }
  return out;
}

TEST(FuzzMinimise, EveryCandidateIsWellFormedAndKeepsItsTracesRays) {
  size_t checked = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Program p = generate(seed);
    for (const Program& c : candidates(p)) {
      EXPECT_LT(statementCount(c.body), statementCount(p.body) + 1) << seed;
      EXPECT_TRUE(samePrograms(renumber(c), c)) << seed;  // positions already consecutive
      EXPECT_EQ(c.rays.size(), size_t(kFuzzLanes) * std::max(c.raysPerLane, 1u));
      // Every ray a candidate reads is one the original held for that lane.
      const std::vector<std::vector<Ray>> got = raysRead(c);
      for (uint32_t lane = 0; lane < kFuzzLanes; lane += 5)
        for (const Ray& r : got[lane]) {
          bool found = false;
          for (uint32_t k = 0; k < std::max(p.raysPerLane, 1u) && !found; ++k)
            found = sameRay(r, p.rays[size_t(lane) * std::max(p.raysPerLane, 1u) + k]);
          EXPECT_TRUE(found) << "seed " << seed << " lane " << lane;
        }
      ++checked;
    }
  }
  EXPECT_GT(checked, 900u);
}

TEST(FuzzMinimise, DeletingATraceKeepsTheOthersRays) {
  const Program p = generate(7);
  size_t first = 0;
  while (first < p.body.size() && p.body[first].op != Op::Trace) ++first;
  ASSERT_LT(first, p.body.size());
  Program c = p;
  c.body.erase(c.body.begin() + first);
  const std::vector<std::vector<Ray>> before = raysRead(p), after = raysRead(renumber(c));
  for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
    ASSERT_EQ(after[lane].size() + 1, before[lane].size()) << lane;  // a top-level trace runs once in every lane
  }
}

TEST(FuzzMinimise, ReachesTheOneStatementAPredicateNeeds) {
  // "Fails" while an execute of h1 remains: the minimum is that statement alone.
  const std::function<bool(const std::vector<Stmt>&)> has = [&](const std::vector<Stmt>& body) {
    for (const Stmt& s : body)
      if ((s.op == Op::Execute && s.object == 1) || has(s.body) || has(s.orElse)) return true;
    return false;
  };
  size_t tried = 0;
  for (uint64_t seed = 1; seed <= 60 && tried < 5; ++seed) {
    const Program p = generate(seed);
    if (!has(p.body) || statementCount(p.body) < 8) continue;
    ++tried;
    MinimiseStats st;
    const Program m = minimise(p, [&](const std::vector<Program>& c) {
      std::vector<bool> out;
      for (const Program& x : c) out.push_back(has(x.body));
      return out;
    }, &st);
    EXPECT_TRUE(has(m.body)) << seed;
    EXPECT_EQ(statementCount(m.body), 1u) << seed;
    EXPECT_EQ(m.body.size(), 1u) << seed;
    EXPECT_GE(st.statementsBefore, 8u);
    EXPECT_GT(st.rounds, 1u);
  }
  EXPECT_EQ(tried, 5u);
}

TEST(FuzzMinimise, ProgramTextRoundTripsExactly) {
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const Program p = generate(seed);
    const std::string text = writeProgram(p);
    EXPECT_TRUE(samePrograms(readProgram(text), p)) << seed;
    EXPECT_EQ(writeProgram(readProgram(text)), text) << seed;
  }
  Program big = generate(3);
  big.seed = 18446744073709551615ull;
  EXPECT_EQ(readProgram(writeProgram(big)).seed, big.seed);
}

TEST(FuzzMinimise, MalformedProgramTextNamesTheLine) {
  const std::string good = writeProgram(generate(5));
  const auto refusedAt = [](const std::string& text) {
    try {
      readProgram(text);
    } catch (const ProgramTextError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusedAt("").find("line 1"), std::string::npos);
  EXPECT_NE(refusedAt("ser-fuzz-program 9\n").find("not a fuzz program"), std::string::npos);
  std::string bad = good;
  bad.replace(bad.find(" op="), 5, " op=99");
  EXPECT_NE(refusedAt(bad).find("op 99 is beyond"), std::string::npos) << refusedAt(bad);
  EXPECT_NE(refusedAt(good.substr(0, good.size() / 2)).find("line"), std::string::npos);
  std::string extra = good + "stmt op=1\n";
  EXPECT_NE(refusedAt(extra).find("after the rays"), std::string::npos) << refusedAt(extra);
  std::string word = good;
  word.replace(word.find(" bits="), 6, " bits=x");
  EXPECT_NE(refusedAt(word).find("not a number"), std::string::npos) << refusedAt(word);
}

}  // namespace
}  // namespace ser::fuzz

// Scores without a device: what counts as killed, survived and equivalent, per tier, and the interval.
#include "tools/mutate/score.h"

#include <gtest/gtest.h>

#include <sstream>

#include <fstream>

namespace ser::mutation {
namespace {

const Operator kPlain{"getter.index", "A->B", Operator::Kind::Opcode};
const Operator kBySpec{"hint.bits", "+1", Operator::Kind::HintBits, 0, 0, 1, 1.0f, "hints never change results"};

Mutant make(const Operator& op, size_t site, std::string outcome, Tier killerTier = Tier::Full) {
  Mutant m{"m.rgen", &op, site, std::move(outcome)};
  if (m.outcome == "killed") m.killer = "some.case";
  m.killerTier = killerTier;
  return m;
}

// An --equivalent file with `text`.
Equivalents fromText(const std::string& text) {
  const std::string path = testing::TempDir() + "/equivalent.txt";
  std::ofstream(path) << "# a comment\n\n" << text;
  return Equivalents(path);
}

TEST(Score, RulesMatchTheSiteKeyAndMayBeKilled) {
  Mutant a = make(kPlain, 0, "survived"), b = make(kPlain, 1, "killed"), c = make(kPlain, 2, "survived");
  a.function = "hintFor";
  b.function = "hintFor";
  c.function = "recordGetters";
  c.what = "GetWorldToObjectNV";
  const Equivalents e = fromText("*|getter.index:*|* @hintFor *  # only a hint\n*=GetWorldToObject*  # within tolerance\n");
  ASSERT_NE(e.why(a), nullptr);
  EXPECT_EQ(*e.why(a), "only a hint");
  EXPECT_EQ(*e.why(c), "within tolerance");
  EXPECT_FALSE(e.listed(a));
  const Scores s = score({a, b, c}, e, Tier::Full);
  EXPECT_EQ(s.total.equivalent, 2u);
  EXPECT_EQ(s.total.killed, 1u);
  EXPECT_TRUE(s.findings.empty());  // a rule's mutant may be killed
  EXPECT_TRUE(s.explained);
  EXPECT_THROW(Equivalents("/nonexistent/file"), std::runtime_error);
}

TEST(Score, KilledSurvivedAndEquivalentsAside) {
  const std::vector<Mutant> ms = {make(kPlain, 0, "killed", Tier::Smoke), make(kPlain, 1, "killed", Tier::Full),
                                  make(kPlain, 2, "survived"), make(kPlain, 3, "survived"),
                                  make(kBySpec, 0, "survived"), make(kPlain, 4, "not_run")};
  const Equivalents equivalent = fromText(ms[3].id() + "  # reads the same value\n");
  const Scores s = score(ms, equivalent, Tier::Full);
  EXPECT_EQ(s.total.killed, 2u);
  EXPECT_EQ(s.total.survived, 1u);
  EXPECT_EQ(s.total.equivalent, 2u);  // declared + by specification
  EXPECT_NEAR(s.total.percent(), 66.67, 0.01);
  EXPECT_EQ(s.families.at("hint.bits").equivalent, 1u);
  EXPECT_EQ(s.killedByTier.at(Tier::Smoke), 1u);
  EXPECT_EQ(s.killedByTier.at(Tier::Default), 1u);
  EXPECT_EQ(s.killedByTier.at(Tier::Full), 2u);
  EXPECT_FALSE(s.complete);   // one not run
  EXPECT_FALSE(s.explained);  // site 2 survives unexplained
  EXPECT_EQ(s.survivors.size(), 3u);
  EXPECT_TRUE(s.findings.empty());
}

// A survivor a case saw at a warning's strength stays a survivor (no kill), is marked in the list with the case
// and its status, is counted in a line of its own, and keeps its mark through the JSON a rescore reads.
TEST(Score, WarnedSurvivorsAreMarkedNotKilled) {
  std::vector<Mutant> ms = {make(kPlain, 0, "killed", Tier::Smoke), make(kPlain, 1, "survived"), make(kPlain, 2, "survived")};
  ms[1].warnedBy = "ser.nv.fuzz_vm.seed_1.programs_1000";
  ms[1].warning = "CompatibilityWarning: 1000 interpreted programs";
  const Equivalents none;
  const Scores s = score(ms, none, Tier::Full);
  EXPECT_EQ(s.total.killed, 1u);
  EXPECT_EQ(s.total.survived, 2u);
  std::ostringstream out;
  printScores(out, s, none);
  EXPECT_NE(out.str().find("[warned: CompatibilityWarning by ser.nv.fuzz_vm.seed_1.programs_1000]"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("1 survivors were seen at a warning's strength"), std::string::npos) << out.str();
  const nlohmann::json j = scoresJson(ms, s, none);
  EXPECT_EQ(j["mutants"][1]["warned_by"], "ser.nv.fuzz_vm.seed_1.programs_1000");
  EXPECT_EQ(j["mutants"][2]["warned_by"], "");
}

TEST(Score, KillsOfEquivalentMutantsAreFindings) {
  const std::vector<Mutant> ms = {make(kBySpec, 0, "killed"), make(kPlain, 0, "killed"), make(kPlain, 1, "killed")};
  const Equivalents equivalent = fromText(ms[1].id() + "  # same value\n" + ms[2].id() + "  # either: undefined\n");
  const Scores s = score(ms, equivalent, Tier::Full);
  ASSERT_EQ(s.findings.size(), 2u);  // the by-spec one and the declared one; "either" may be killed
  EXPECT_NE(s.findings[0].find("equivalent by specification but killed"), std::string::npos);
  EXPECT_NE(s.findings[1].find(ms[1].id()), std::string::npos);
  EXPECT_EQ(s.total.killed, 2u);  // a by-spec kill is no score
}

TEST(Score, TiersAboveTheRunsAreNotReported) {
  const Scores s = score({make(kPlain, 0, "killed", Tier::Smoke)}, Equivalents(), Tier::Smoke);
  EXPECT_EQ(s.killedByTier.size(), 1u);
}

TEST(Score, WilsonIntervalMatchesHandComputedValues) {
  // p = 0.95, n = 100: center (0.95 + 1.92/100) / 1.0384 = 0.9334, half-width 0.0451.
  const Interval i = wilson95(95, 100);
  EXPECT_NEAR(i.low, 88.83, 0.02);
  EXPECT_NEAR(i.high, 97.85, 0.02);
  const Interval all = wilson95(50, 50);  // no survivor seen is not proof of none
  EXPECT_NEAR(all.high, 100.0, 1e-9);
  EXPECT_NEAR(all.low, 92.87, 0.02);
  EXPECT_EQ(wilson95(0, 0).low, 0.0);
}

// --rescore reads runs back: a run continued with --from is complete when its parts cover every candidate.
std::string writeRun(const std::string& name, size_t from, size_t examined, std::vector<size_t> sites,
                     uint64_t seed = 1) {
  nlohmann::json j = {{"seed", seed}, {"candidates", 10}, {"tier", "full"}, {"filter", "*"}, {"modules", "*"},
                      {"operators", "*"}, {"from", from}, {"examined", examined}, {"device", "test"}};
  j["mutants"] = nlohmann::json::array();
  for (size_t site : sites)
    j["mutants"].push_back({{"module", "m.rgen"}, {"family", "getter.index"}, {"operator", "GetInstanceIdNV->GetPrimitiveIndexNV"},
                            {"site", site}, {"outcome", site % 2 ? "survived" : "killed"}, {"killed_by", site % 2 ? "" : "ser.nv.x"}});
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << j.dump();
  return path;
}

TEST(RecordedRuns, PartsOfOneRunAreCompleteWhenTheyCoverEveryCandidate) {
  const std::string a = writeRun("a.json", 0, 4, {0, 1}), b = writeRun("b.json", 4, 10, {4, 5, 6});
  const RecordedRuns one = loadRuns({a});
  EXPECT_FALSE(one.complete);
  EXPECT_EQ(one.examined, 4u);
  const RecordedRuns both = loadRuns({b, a});
  EXPECT_TRUE(both.complete);
  EXPECT_EQ(both.mutants.size(), 5u);
  const Scores s = score(both.mutants, Equivalents(), Tier::Full);
  EXPECT_EQ(s.total.killed, 3u);
  EXPECT_EQ(s.total.survived, 2u);
  // A gap leaves it a sample.
  EXPECT_FALSE(loadRuns({writeRun("c.json", 5, 10, {7}), a}).complete);
}

TEST(RecordedRuns, PartsOfDifferentRunsOrTheSameMutantTwiceAreErrors) {
  const std::string a = writeRun("d.json", 0, 4, {0, 1});
  EXPECT_THROW(loadRuns({a, writeRun("e.json", 4, 10, {4}, 2)}), std::runtime_error);  // another seed
  EXPECT_THROW(loadRuns({a, writeRun("f.json", 4, 10, {1})}), std::runtime_error);     // site 1 again
  std::ofstream(testing::TempDir() + "/g.json") << "{ not json";
  EXPECT_THROW(loadRuns({testing::TempDir() + "/g.json"}), std::runtime_error);
  EXPECT_THROW(loadRuns({testing::TempDir() + "/missing.json"}), std::runtime_error);
}

}  // namespace
}  // namespace ser::mutation

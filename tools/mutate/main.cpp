// ser-mutate: the suite's mutation score. Each mutant is one fault in one SPIR-V module (mutator.h); the
// cases that use that module run against it, and the mutant is killed when one of them, passing on the
// unmutated modules, fails (Fail, Crash, Timeout). Survivors are holes in the suite or equivalent mutants.
// Operators whose mutants are all equivalent by specification (Operator::equivalentBySpec: hint.bits) still
// run, but are scored as equivalent; a kill of one is reported as a finding (and fails --expect-all-killed).
//
//   1. Discovery: the selected cases run once unmutated, recording which modules each case uses (compiled
//      during it, or behind a shared object it reads: Session::takeUsedModules) and their SPIR-V. Cases
//      that do not pass then (or are NotSupported) cannot kill and are left out.
//   2. Mutants: every operator at every site of every module a passing case uses and --modules matches, in
//      an order shuffled by --seed; those that spirv-val rejects are skipped (counted as invalid). Because
//      the order is random, a run stopped early (--max-mutants, --seconds, SIGTERM) has scored a uniform
//      sample of the mutants: the overall score then comes with its 95% interval.
//   3. Each mutant: a new Session (so shared pipelines are rebuilt with the mutated module) and the cases of
//      its module, smallest tier first and, within a tier, those that killed earlier mutants first, until
//      one kills it.
// Discovery slices and mutants are jobs of forked workers (workers.h, --jobs): a mutant that crashes
// the driver (an index swapped into a buffer address) or hangs it is killed by the case that was running
// (Crash, or Timeout after --timeout s), and only its worker is replaced. With several workers a Timeout
// is checked again with the mutant alone on the device, so that a neighbour's load cannot cause it.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "framework/core/case.h"
#include "framework/core/filter.h"
#include "framework/core/session.h"
#include "framework/core/tier.h"
#include "tools/mutate/discovery.h"
#include "tools/mutate/mutator.h"
#include "tools/mutate/workers.h"
#include "tools/mutate/score.h"
#include "framework/shader/compiler.h"
#include "framework/vk/instance.h"
#include "runner/stop_signal.h"

namespace {

using namespace ser::mutation;

// Presets of --filter and --modules (explicit options win).
struct TierPreset {
  const char* filter;
  const char* modules;
};
const std::map<std::string, TierPreset> kTiers = {
    // CI on lavapipe: the capture pipeline's built-ins against the scenes that tell them apart.
    {"smoke",
     {"scene.multi_instance:scene.aabb_spheres:scene.mixed_triangles_aabbs:scene.extreme_t_range",
      "capture*:intersection_sphere.rint"}},
    // Every scene and every hit-object case (the latter NotSupported, hence left out, without SER).
    {"default", {"scene.*:ser.*", "*"}},
    {"full", {"*", "*"}},
};

bool stopping() { return ser::stopSignal() != 0; }

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

// Every (module, operator, site), in a random order fixed by `seed` (Fisher-Yates on mt19937_64, whose
// output the standard fixes; std::shuffle's algorithm it does not).
std::vector<Mutant> candidates(const Discovery& d, const ser::CaseFilter& moduleFilter,
                               const std::vector<std::string>& opPatterns, uint64_t seed) {
  std::vector<Mutant> out;
  for (const auto& [name, spirv] : d.modules) {
    if (!moduleFilter.matches(name)) continue;
    for (const Operator& op : allOperators()) {
      if (!std::any_of(opPatterns.begin(), opPatterns.end(),
                       [&](const std::string& p) { return ser::wildcardMatch(p, op.id()); }))
        continue;
      const size_t n = countSites(spirv, op);
      for (size_t s = 0; s < n; ++s) out.push_back({name, &op, s});
    }
  }
  std::mt19937_64 rng(seed);
  for (size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng() % i]);
  return out;
}

// --rescore FILE...: the scores of runs' --json again, with the current --equivalent rules (what counts as
// equivalent is analysis; which mutants a run killed is measurement, kept as it was). Several files are the
// parts of one run continued with --from (same seed and candidates): together they are complete when their
// candidate ranges cover every candidate.
int rescore(const std::vector<std::string>& paths, const Equivalents& equivalent, const std::string& json) {
  const RecordedRuns runs = loadRuns(paths);
  const std::vector<Mutant>& mutants = runs.mutants;
  const nlohmann::json& first = runs.first;
  const bool complete = runs.complete;
  const size_t covered = runs.examined;
  const ser::Tier tier = ser::parseTier(first.value("tier", "full")).value_or(ser::Tier::Full);
  const Scores scores = score(mutants, equivalent, tier);
  std::cout << "ser-mutate: " << paths.size() << " run file(s) (" << first.value("device", "?") << ", "
            << mutants.size() << " mutants) rescored with "
            << (equivalent.path().empty() ? "no rules" : equivalent.path()) << "\n";
  printScores(std::cout, scores, equivalent);
  const size_t scored = scores.total.killed + scores.total.survived;
  const Interval ci = wilson95(scores.total.killed, scored);
  char line[200];
  std::snprintf(line, sizeof line, "overall score %.1f%%, 95%% interval %.1f%% to %.1f%%%s\n", scores.total.percent(),
                ci.low, ci.high,
                complete ? " (every candidate: the score itself)"
                         : " (a random sample of the run's candidates)");
  std::cout << line;
  if (!json.empty()) {
    nlohmann::json j = scoresJson(mutants, scores, equivalent);
    for (const char* key : {"device", "tier", "filter", "modules", "operators", "cases", "modules_used", "candidates", "seed"})
      if (first.contains(key)) j[key] = first[key];
    j["examined"] = covered;
    j["sampled"] = !complete;
    j["score_interval95"] = {ci.low, ci.high};
    j["rescored_from"] = paths;
    std::ofstream out(json);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + json);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mutation score of the SER conformance suite: one SPIR-V fault at a time", "ser-mutate"};
  std::string tier = "default", filter, modules, operators = "*", device, validation = "off", json, equivalentFile;
  bool list = false, expectKilled = false, keepGoing = false;
  unsigned timeout = 60, jobs = 1, seconds = 0;
  size_t maxMutants = 0;
  uint64_t seed = 1;
  app.add_option("--tier", tier, "smoke (CI: capture modules x 4 scenes), default (scene.* and ser.*), full (*)")
      ->check(CLI::IsMember({"smoke", "default", "full"}));
  app.add_option("--filter", filter, "the cases to run against each mutant (GoogleTest-style; default: the tier's)");
  app.add_option("--modules", modules, "the modules to mutate, by compileGlsl name (wildcards; default: the tier's)");
  app.add_option("--operators", operators,
                 "operators, as FAMILY:NAME patterns, comma-separated, e.g. 'builtin.*', 'execute.*', 'float.ulp:4ulp' "
                 "(default *; mutator.h lists them)");
  app.add_option("--device", device, "physical device: index or substring of its name (default: the first)");
  app.add_option("--validation", validation, "Khronos validation layer: on, off (default), auto")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  app.add_option("--json", json, "write every mutant and the scores to FILE")->type_name("FILE");
  app.add_option("--equivalent", equivalentFile, "known survivors: 'ID  # why' per line, or rules 'PATTERN  # why' (score.h: Equivalents)")
      ->type_name("FILE");
  app.add_flag("--expect-all-killed", expectKilled,
               "exit 1 unless every mutant ran and is killed or listed in --equivalent (and every listed one survives)");
  app.add_flag("--keep-going", keepGoing, "run every case of the module against every mutant (default: stop at the first kill)");
  app.add_option("--timeout", timeout, "seconds a mutant may run before it counts as killed (Timeout; default 60)")
      ->check(CLI::Range(1u, 86400u));
  app.add_option("--jobs", jobs, "worker processes running mutants at once (default 1)")->check(CLI::Range(1u, 64u));
  app.add_option("--seed", seed, "the seed of the mutants' random order (default 1)");
  app.add_option("--max-mutants", maxMutants, "score a random sample of N mutants (default: all)");
  app.add_option("--seconds", seconds, "start no mutant after S seconds: a random sample of what fits (default: no limit)");
  app.add_flag("--list", list, "list the valid mutants and exit");
  std::vector<std::string> rescoreFiles;
  app.add_option("--rescore", rescoreFiles,
                 "score the mutants of earlier --json FILEs (one run, or its parts made with --from) again with the "
                 "current --equivalent rules (no device)")
      ->type_name("FILE...");
  size_t from = 0;
  app.add_option("--from", from,
                 "start at candidate N of the seeded order: continues a run that examined N (its --json 'examined')");
  CLI11_PARSE(app, argc, argv);
  if (filter.empty()) filter = kTiers.at(tier).filter;
  if (modules.empty()) modules = kTiers.at(tier).modules;

  // The tier also bounds the cases by ser::tierOf, as in ser-suite.
  const ser::Tier caseTier = *ser::parseTier(tier);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const ser::CaseFilter caseFilter(filter), moduleFilter(modules);
  // Operator patterns are matched against "family:name", where names hold '-': split on ',' only.
  std::vector<std::string> opPatterns;
  for (size_t b = 0, e; b <= operators.size(); b = e + 1) {
    e = std::min(operators.find(',', b), operators.size());
    opPatterns.push_back(operators.substr(b, e - b));
  }
  // SIGTERM or SIGINT (a job's time limit): the mutants running end, no other starts, and the scores of
  // those that ran are printed and written.
  ser::installStopHandlers();

  try {
    const Equivalents equivalent = equivalentFile.empty() ? Equivalents() : Equivalents(equivalentFile);
    if (!rescoreFiles.empty()) return rescore(rescoreFiles, equivalent, json);
    // The device, from one worker: no device is exit 3 before anything else runs.
    std::string deviceName, noDevice;
    runWorkers(
        {1, static_cast<double>(timeout)},
        [&]() -> JobRunner {
          std::shared_ptr<WorkerVulkan> vk;
          std::string missing;
          try {
            vk = std::make_shared<WorkerVulkan>(validation, device);
          } catch (const ser::NoDeviceError& e) {
            missing = e.what();
          }
          return [vk, missing](const std::string&, std::ostream& out) {
            out << (vk ? "device " + vk->info.name : "none " + missing) << std::endl;
          };
        },
        [n = 0]() mutable -> std::optional<std::string> { return n++ ? std::nullopt : std::optional<std::string>("name"); },
        [&](const JobEnd& e) {
          const std::string line = firstLine(e.output);
          (line.rfind("device ", 0) == 0 ? deviceName : noDevice) = line.substr(line.find(' ') + 1);
        },
        stopping);
    if (deviceName.empty()) throw ser::NoDeviceError(noDevice);

    // 1. Discovery.
    std::vector<const ser::Case*> selected;
    for (const ser::Case& c : ser::allCases())
      if (caseFilter.matches(c.name) && ser::inTier(c.name, caseTier)) selected.push_back(&c);
    const Discovery d = discover(selected, jobs, timeout, validation, device, stopping);
    std::cout << "ser-mutate on " << deviceName << ", tier " << tier << ", cases '" << filter << "', modules '"
              << modules << "', " << jobs << " worker(s)\n";
    for (const std::string& c : d.leftOut) std::cout << "  left out: " << c << "\n";
    std::cout << d.cases.size() << " cases pass unmutated, using " << d.modules.size() << " modules (discovery "
              << static_cast<int>(elapsed() + 0.5) << " s)\n";
    if (d.cases.empty()) {
      std::cerr << "ser-mutate: no selected case passes unmutated: nothing can kill a mutant\n";
      return 4;
    }

    // 2. Mutants, validated as they are handed out (a full list of 10^4 mutated modules would not fit).
    std::vector<Mutant> pool = candidates(d, moduleFilter, opPatterns, seed);
    size_t examined = std::min(from, pool.size()), invalid = 0;  // candidates looked at, from the start of the order
    std::vector<Mutant> mutants;  // the valid ones handed out, in order
    // The next valid mutant and its SPIR-V, or nothing.
    const auto nextValid = [&]() -> std::optional<std::vector<uint32_t>> {
      while (examined < pool.size()) {
        Mutant m = pool[examined++];
        auto mutated = *apply(d.modules.at(m.module), *m.op, m.site);
        try {
          ser::validateSpirv(mutated, m.module);
        } catch (const ser::ShaderError&) {
          ++invalid;  // e.g. an object-space built-in in a miss shader
          continue;
        }
        const SiteInfo info = describeSite(d.modules.at(m.module), *m.op, m.site);
        m.function = info.function;
        m.what = info.what;
        mutants.push_back(std::move(m));
        return mutated;
      }
      return std::nullopt;
    };
    if (list) {
      while (nextValid()) std::cout << mutants.back().key() << "\n";
      std::cout << mutants.size() << " mutants (" << invalid << " more rejected by spirv-val), in the order of seed "
                << seed << "\n";
      return 0;
    }
    std::cout << pool.size() << " candidate mutants (operator sites; spirv-val rejects some as they come), seed "
              << seed << "\n";

    // 3. Runs. A job is "INDEX\tOPERATOR\tSITE\tMODULE\tCASE..." (CASE: indices into d.cases); the worker answers "case I"
    // before each case, "killed I\tWHY" and "applied N" at the end.
    std::vector<size_t> order(d.cases.size());  // smallest tier first; within a tier, recent killers first
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto byTier = [&] {
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return ser::tierOf(d.cases[a]->name) < ser::tierOf(d.cases[b]->name);
      });
    };
    byTier();
    // Workers are forked before the mutants are handed out: a job names its mutant in full.
    const auto jobFor = [&](size_t index) {
      const Mutant& m = mutants[index];
      const std::vector<size_t>& uses = d.moduleCases.at(m.module);
      const std::set<size_t> usesSet(uses.begin(), uses.end());
      const size_t op = static_cast<size_t>(m.op - allOperators().data());
      std::string line = std::to_string(index) + "\t" + std::to_string(op) + "\t" + std::to_string(m.site) + "\t" + m.module + "\t";
      for (size_t c : order)
        if (usesSet.count(c)) line += std::to_string(c) + " ";
      return line;
    };
    const auto makeRunner = [&]() -> JobRunner {
      auto vk = std::make_shared<WorkerVulkan>(validation, device);
      return [vk, &d, keepGoing](const std::string& job, std::ostream& out) {
        std::vector<std::string> field;
        std::istringstream fields(job);
        for (std::string f; std::getline(fields, f, '\t');) field.push_back(f);
        const Mutant m{field.at(3), &allOperators().at(std::stoul(field.at(1))), std::stoul(field.at(2))};
        const std::vector<uint32_t> mutated = *apply(d.modules.at(m.module), *m.op, m.site);
        std::istringstream in(field.size() > 4 ? field[4] : "");
        size_t applied = 0;
        ser::setSpirvHook([&](std::string_view name, std::vector<uint32_t>& spirv) {
          if (name == m.module) spirv = mutated, ++applied;
        });
        {
          ser::Session session(vk->info);
          for (size_t c; in >> c;) {
            out << "case " << c << std::endl;
            const ser::Result r = ser::runCase(session, *d.cases[c]);
            if (!ser::isFailure(r.status)) continue;
            out << "killed " << c << "\t" << ser::statusName(r.status) << ": " << firstLine(r.message) << std::endl;
            if (!keepGoing) break;
          }
        }
        ser::setSpirvHook(nullptr);
        out << "applied " << applied << std::endl;
      };
    };
    size_t finished = 0;
    const auto record = [&](const JobEnd& e, bool rerun) {
      const size_t index = std::stoul(e.job.substr(0, e.job.find('\t')));
      Mutant& m = mutants[index];
      m.killer.clear();
      m.message.clear();
      size_t applied = 0;
      std::string running;
      std::istringstream lines(e.output);
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind("case ", 0) == 0) running = d.cases[std::stoul(line.substr(5))]->name;
        if (line.rfind("applied ", 0) == 0) applied = std::stoul(line.substr(8));
        if (line.rfind("killed ", 0) == 0 && m.killer.empty()) {
          const size_t tab = line.find('\t');
          m.killer = d.cases[std::stoul(line.substr(7, tab - 7))]->name;
          m.message = line.substr(tab + 1);
        }
      }
      if (e.death && m.killer.empty()) {
        m.killer = running.empty() ? "(before any case)" : running;
        m.message = e.timedOut ? "Timeout" : "Crash: wait status " + std::to_string(*e.death);
      }
      if (!m.killer.empty() && !keepGoing && m.killer.front() != '(') {  // killers first for the next mutants
        const auto it = std::find_if(order.begin(), order.end(), [&](size_t c) { return d.cases[c]->name == m.killer; });
        if (it != order.end()) std::rotate(order.begin(), it, it + 1);
        byTier();
      }
      if (!m.killer.empty()) m.killerTier = killerTierOf(m.killer);
      m.outcome = !m.killer.empty() ? "killed" : applied ? "survived" : "not_exercised";
      std::cout << "[" << (rerun ? "rerun" : std::to_string(++finished)) << "] " << m.outcome << "  " << m.id()
                << (m.killer.empty() ? "" : "  by " + m.killer + " (" + m.message.substr(0, 60) + ")") << "\n";
      std::cout.flush();
    };
    bool stoppedEarly = false;  // by --max-mutants or --seconds: a sample
    runWorkers(
        {jobs, static_cast<double>(timeout)}, makeRunner,
        [&]() -> std::optional<std::string> {
          if ((maxMutants && mutants.size() >= maxMutants) || (seconds && elapsed() >= seconds)) {
            stoppedEarly = examined < pool.size();
            return std::nullopt;
          }
          if (!nextValid()) return std::nullopt;
          return jobFor(mutants.size() - 1);
        },
        [&](const JobEnd& e) { record(e, false); }, stopping);
    // With several workers, a Timeout may be a neighbour's doing: each is run again alone.
    std::vector<size_t> recheck;
    for (size_t i = 0; i < mutants.size(); ++i)
      if (jobs > 1 && mutants[i].outcome == "killed" && mutants[i].message.rfind("Timeout", 0) == 0)
        recheck.push_back(i);
    if (!recheck.empty() && !ser::stopSignal()) {
      std::cout << recheck.size() << " Timeout kill(s) with " << jobs << " workers: each runs again alone\n";
      size_t next = 0;
      runWorkers(
          {1, static_cast<double>(timeout)}, makeRunner,
          [&]() -> std::optional<std::string> {
            if (next == recheck.size()) return std::nullopt;
            return jobFor(recheck[next++]);
          },
          [&](const JobEnd& e) { record(e, true); }, stopping);
    }
    // A part (--from) or a stopped run is a sample; parts together may be complete (--rescore).
    const bool sampled = from > 0 || stoppedEarly || (ser::stopSignal() && examined < pool.size());

    // Scores.
    const Scores scores = score(mutants, equivalent, caseTier);
    printScores(std::cout, scores, equivalent);
    const size_t scored = scores.total.killed + scores.total.survived;
    const Interval ci = wilson95(scores.total.killed, scored);
    if (sampled) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "a random sample (seed %llu): %zu of the %zu candidate sites examined, %zu valid mutants run; "
                    "overall score %.1f%%, 95%% interval %.1f%% to %.1f%%\n",
                    static_cast<unsigned long long>(seed), examined, pool.size(), mutants.size(),
                    scores.total.percent(), ci.low, ci.high);
      std::cout << line;
    }
    if (ser::stopSignal())
      std::cout << "stopped by signal " << ser::stopSignal() << ": " << pool.size() - examined << " of the " << pool.size()
                << " candidate sites not examined (the scores above are of the " << mutants.size() << " mutants that ran)\n";
    std::cout << mutants.size() << " mutants, " << d.cases.size() << " cases, " << invalid << " invalid, "
              << static_cast<int>(elapsed() + 0.5) << " s\n";

    if (!json.empty()) {
      nlohmann::json j = scoresJson(mutants, scores, equivalent);
      j["device"] = deviceName;
      j["tier"] = tier;
      j["filter"] = filter;
      j["modules"] = modules;
      j["operators"] = operators;
      j["cases"] = d.cases.size();
      j["modules_used"] = d.modules.size();
      j["candidates"] = pool.size();
      j["from"] = std::min(from, pool.size());
      j["examined"] = examined;
      j["invalid_mutants"] = invalid;
      j["seed"] = seed;
      j["jobs"] = jobs;
      j["sampled"] = sampled;
      j["score_interval95"] = {ci.low, ci.high};
      j["seconds"] = elapsed();
      std::ofstream out(json);
      out << j.dump(2) << "\n";
      if (!out) {
        std::cerr << "ser-mutate: cannot write " << json << "\n";
        return 5;
      }
    }
    if (ser::stopSignal()) return 128 + ser::stopSignal();
    const bool ok = scores.complete && scores.explained && scores.findings.empty() && !sampled;
    return expectKilled && !ok ? 1 : 0;
  } catch (const ser::NoDeviceError& e) {
    std::cerr << "ser-mutate: no Vulkan device: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "ser-mutate: error: " << e.what() << "\n";
    return ser::stopSignal() ? 128 + ser::stopSignal() : 5;
  }
}

// ser-mutate: the suite's mutation score. Each mutant is one fault in one SPIR-V module (mutator.h); the
// selected cases run against it in this process, and the mutant is killed when a case that passes on the
// unmutated modules fails (Fail, Crash, Timeout). Survivors are holes in the suite or equivalent mutants.
// Operators whose mutants are all equivalent by specification (Operator::equivalentBySpec: hint.bits) still
// run, but are scored as equivalent; a kill of one is reported as a finding (and fails --expect-all-killed).
//
//   1. Discovery: the selected cases run once unmutated, with a hook that records every module compileGlsl
//      returns. Cases that do not pass then (or are NotSupported) cannot kill and are left out.
//   2. Mutants: every operator at every site of every recorded module that matches --modules; those that
//      spirv-val rejects are skipped (counted as invalid).
//   3. Each mutant: a new Session (so shared pipelines are rebuilt with the mutated module), the cases in
//      order until one kills it (cases that killed earlier mutants first).
// Discovery and each mutant run in a forked child process that makes its own Vulkan instance (the parent
// never makes one, so forking is safe): a mutant that crashes the driver (an index swapped into a buffer
// address) or hangs it is killed by the case that was running (Crash, or Timeout after --timeout s).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <functional>
#include <sstream>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "framework/core/case.h"
#include "framework/core/filter.h"
#include "framework/core/session.h"
#include "framework/core/tier.h"
#include "framework/mutation/mutator.h"
#include "framework/shader/compiler.h"
#include "framework/vk/instance.h"

namespace {

using ser::mutation::Operator;

struct Mutant {
  std::string module;
  const Operator* op;
  size_t site;
  std::vector<uint32_t> spirv;  // the mutated module
  std::string outcome;          // killed, survived, not_exercised
  std::string killer, message;  // the case that killed it and the first line of its message
  ser::Tier killerTier = ser::Tier::Full;  // the killer's tier: cases run smallest tier first
  std::string id() const { return module + "|" + op->id() + "|" + std::to_string(site); }
};

// Presets of --filter and --modules (explicit options win).
struct Tier {
  const char* filter;
  const char* modules;
};
const std::map<std::string, Tier> kTiers = {
    // CI on lavapipe: the capture pipeline's built-ins against the scenes that tell them apart.
    {"smoke",
     {"scene.multi_instance:scene.aabb_spheres:scene.mixed_triangles_aabbs:scene.extreme_t_range",
      "capture*:intersection_sphere.rint"}},
    // Every scene and every hit-object case (the latter NotSupported, hence left out, without SER).
    {"default", {"scene.*:ser.*", "*"}},
    {"full", {"*", "*"}},
};

volatile std::sig_atomic_t gStopSignal = 0;

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

// --equivalent FILE: "MUTANT_ID  # why" per line; '#' lines and blank lines are comments. A listed mutant
// must survive, unless its reason starts with "either" (its outcome depends on undefined reads).
std::map<std::string, std::string> loadEquivalent(const std::string& path) {
  std::map<std::string, std::string> out;
  if (path.empty()) return out;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t hash = line.find(" #");
    std::string id = line.substr(0, hash);
    while (!id.empty() && (id.back() == ' ' || id.back() == '\t')) id.pop_back();
    out[id] = hash == std::string::npos ? "" : line.substr(line.find_first_not_of(" #", hash));
  }
  return out;
}

// Runs `body` in a forked child; what it writes to the stream comes back with its wait status. The child
// ends with _exit: no destructor or atexit handler of the parent's state runs twice.
std::pair<std::string, int> inChild(const std::function<void(std::ostream&)>& body) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    std::ostringstream out;
    int status = 0;
    // Streamed line by line, so that the parent knows which case ran when a crash ends the child.
    struct LineOut : std::stringbuf {
      int fd;
      explicit LineOut(int f) : fd(f) {}
      int sync() override {
        const std::string s = str();
        for (size_t done = 0; done < s.size();) {
          const ssize_t n = write(fd, s.data() + done, s.size() - done);
          if (n <= 0) return -1;
          done += static_cast<size_t>(n);
        }
        str("");
        return 0;
      }
    } buf(fds[1]);
    std::ostream stream(&buf);
    try {
      body(stream);
    } catch (const ser::NoDeviceError& e) {
      std::cerr << "ser-mutate: no Vulkan device: " << e.what() << "\n";
      status = 3;
    } catch (const std::exception& e) {
      std::cerr << "ser-mutate: child: " << e.what() << "\n";
      status = 5;
    }
    stream.flush();
    std::cout.flush();
    _exit(status);
  }
  close(fds[1]);
  std::string text;
  char chunk[65536];
  for (ssize_t n; (n = read(fds[0], chunk, sizeof chunk)) > 0;) text.append(chunk, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {text, status};
}

ser::ValidationMode validationMode(const std::string& v) {
  return v == "on" ? ser::ValidationMode::Required : v == "off" ? ser::ValidationMode::Off : ser::ValidationMode::Auto;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mutation score of the SER conformance suite: one SPIR-V fault at a time", "ser-mutate"};
  std::string tier = "default", filter, modules, operators = "*", device, validation = "off", json, equivalentFile;
  bool list = false, expectKilled = false, keepGoing = false;
  unsigned timeout = 60;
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
  app.add_option("--equivalent", equivalentFile, "known survivors (equivalent mutants, or holes): 'ID  # why' per line")
      ->type_name("FILE");
  app.add_flag("--expect-all-killed", expectKilled,
               "exit 1 unless every mutant is killed or listed in --equivalent (and every listed one survives)");
  app.add_flag("--keep-going", keepGoing, "run every case against every mutant (default: stop at the first kill)");
  app.add_option("--timeout", timeout, "seconds a mutant may run before it counts as killed (Timeout; default 60)");
  app.add_flag("--list", list, "list the valid mutants and exit");
  CLI11_PARSE(app, argc, argv);
  if (filter.empty()) filter = kTiers.at(tier).filter;
  if (modules.empty()) modules = kTiers.at(tier).modules;

  // The tier also bounds the cases by ser::tierOf, as in ser-suite.
  const ser::Tier caseTier = *ser::parseTier(tier);
  const auto start = std::chrono::steady_clock::now();
  const ser::CaseFilter caseFilter(filter), moduleFilter(modules);
  // Operator patterns are matched against "family:name", where names hold '-': split on ',' only.
  std::vector<std::string> opPatterns;
  for (size_t b = 0, e; b <= operators.size(); b = e + 1) {
    e = std::min(operators.find(',', b), operators.size());
    opPatterns.push_back(operators.substr(b, e - b));
  }
  const auto opSelected = [&](const Operator& op) {
    return std::any_of(opPatterns.begin(), opPatterns.end(),
                       [&](const std::string& p) { return ser::wildcardMatch(p, op.id()); });
  };

  try {
    const auto equivalent = loadEquivalent(equivalentFile);
    // 1. Discovery, in a child: the device, the cases that pass unmutated, every module compiled.
    const auto [discovery, discoveryStatus] = inChild([&](std::ostream& out) {
      nlohmann::json j;
      std::map<std::string, std::vector<uint32_t>> modules;
      ser::setSpirvHook([&](std::string_view name, std::vector<uint32_t>& spirv) { modules.emplace(name, spirv); });
      ser::Instance instance(validationMode(validation));
      const ser::DeviceInfo& info = instance.select(device);
      j["device"] = info.name;
      j["cases"] = nlohmann::json::array();
      {
        ser::Session session(info);
        for (const ser::Case& c : ser::allCases()) {
          if (!caseFilter.matches(c.name) || !ser::inTier(c.name, caseTier)) continue;
          const ser::Result r = ser::runCase(session, c);
          if (r.status == ser::Status::Pass || r.status == ser::Status::QualityWarning)
            j["cases"].push_back(c.name);
          else if (r.status != ser::Status::NotSupported)
            j["left_out"].push_back(c.name + " (" + std::string(ser::statusName(r.status)) + " unmutated)");
        }
      }
      j["modules"] = modules;
      out << j.dump() << std::flush;
    });
    if (!WIFEXITED(discoveryStatus) || WEXITSTATUS(discoveryStatus) != 0) {
      std::cerr << "ser-mutate: the unmutated run failed (wait status " << discoveryStatus << ")\n";
      return WIFEXITED(discoveryStatus) ? WEXITSTATUS(discoveryStatus) : 5;
    }
    const nlohmann::json found = nlohmann::json::parse(discovery);
    const std::string deviceName = found["device"];
    std::cout << "ser-mutate on " << deviceName << ", tier " << tier << ", cases '" << filter << "', modules '"
              << modules << "'\n";
    for (const auto& c : found.value("left_out", nlohmann::json::array()))
      std::cout << "  left out: " << c.get<std::string>() << "\n";
    std::vector<const ser::Case*> cases;
    for (const auto& name : found["cases"])
      for (const ser::Case& c : ser::allCases())
        if (c.name == name.get<std::string>()) cases.push_back(&c);
    const auto seen = found["modules"].get<std::map<std::string, std::vector<uint32_t>>>();
    std::cout << cases.size() << " cases pass unmutated; " << seen.size() << " modules compiled\n";
    // Smallest tier first, so that the first killer's tier is the smallest tier that kills the mutant (the
    // per-tier scores below); within a tier, the reordering by past kills keeps the run short.
    const auto byTier = [&] {
      std::stable_sort(cases.begin(), cases.end(),
                       [](const ser::Case* a, const ser::Case* b) { return ser::tierOf(a->name) < ser::tierOf(b->name); });
    };
    byTier();
    if (cases.empty()) {
      std::cerr << "ser-mutate: no selected case passes unmutated: nothing can kill a mutant\n";
      return 4;
    }

    // 2. Mutants.
    std::vector<Mutant> mutants;
    size_t invalid = 0;
    for (const auto& [name, spirv] : seen) {
      if (!moduleFilter.matches(name)) continue;
      for (const Operator& op : ser::mutation::allOperators()) {
        if (!opSelected(op)) continue;
        const size_t n = ser::mutation::countSites(spirv, op);
        for (size_t s = 0; s < n; ++s) {
          auto mutated = *ser::mutation::apply(spirv, op, s);
          try {
            ser::validateSpirv(mutated, name);
          } catch (const ser::ShaderError&) {
            ++invalid;  // e.g. an object-space built-in in a miss shader
            continue;
          }
          mutants.push_back({name, &op, s, std::move(mutated), "", "", ""});
        }
      }
    }
    std::cout << mutants.size() << " mutants (" << invalid << " more rejected by spirv-val, skipped)\n";
    if (list) {
      for (const Mutant& m : mutants) std::cout << m.id() << "\n";
      return 0;
    }
    if (mutants.empty()) {
      std::cerr << "ser-mutate: no mutant: no operator applies to the selected modules\n";
      return 4;
    }

    // 3. Runs.
    // SIGTERM or SIGINT (a job's time limit): the mutant running ends, the rest are not run, and the scores
    // of those that ran are printed and written.
    struct sigaction stop {};
    stop.sa_handler = [](int sig) { gStopSignal = sig; };
    stop.sa_flags = SA_RESTART;
    sigemptyset(&stop.sa_mask);
    for (int sig : {SIGTERM, SIGINT}) sigaction(sig, &stop, nullptr);
    for (size_t i = 0; i < mutants.size(); ++i) {
      Mutant& m = mutants[i];
      if (gStopSignal) {
        m.outcome = "not_run";
        continue;
      }
      // The child reports "case NAME" before each case, "killed NAME\tWHY" and "applied N" at the end.
      const auto [report, status] = inChild([&](std::ostream& out) {
        alarm(timeout);  // a hang ends the child with SIGALRM: a Timeout
        size_t applied = 0;
        ser::setSpirvHook([&](std::string_view name, std::vector<uint32_t>& spirv) {
          if (name == m.module) spirv = m.spirv, ++applied;
        });
        ser::Instance instance(validationMode(validation));
        const ser::DeviceInfo& info = instance.select(device);
        {
          ser::Session session(info);
          for (const ser::Case* c : cases) {
            out << "case " << c->name << std::endl;
            const ser::Result r = ser::runCase(session, *c);
            if (!ser::isFailure(r.status)) continue;
            out << "killed " << c->name << "\t" << ser::statusName(r.status) << ": " << firstLine(r.message) << std::endl;
            if (!keepGoing) break;
          }
        }
        out << "applied " << applied << std::endl;
      });
      size_t applied = 0;
      std::string running;
      std::istringstream lines(report);
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind("case ", 0) == 0) running = line.substr(5);
        if (line.rfind("applied ", 0) == 0) applied = std::stoul(line.substr(8));
        if (line.rfind("killed ", 0) == 0 && m.killer.empty()) {
          const size_t tab = line.find('\t');
          m.killer = line.substr(7, tab - 7);
          m.message = line.substr(tab + 1);
        }
      }
      if (WIFSIGNALED(status) && m.killer.empty()) {
        m.killer = running.empty() ? "(before any case)" : running;
        m.message = WTERMSIG(status) == SIGALRM ? "Timeout" : "Crash: signal " + std::to_string(WTERMSIG(status));
      } else if (!WIFSIGNALED(status) && WEXITSTATUS(status) != 0 && m.killer.empty()) {
        throw std::runtime_error("the run of mutant " + m.id() + " failed (exit " + std::to_string(WEXITSTATUS(status)) + ")");
      }
      if (!m.killer.empty() && !keepGoing) {  // killers first for the next mutants
        auto it = std::find_if(cases.begin(), cases.end(), [&](const ser::Case* c) { return c->name == m.killer; });
        if (it != cases.end()) std::rotate(cases.begin(), it, it + 1);
        byTier();
      }
      // "(before any case)": the mutant crashed the child before its first case, which every tier would see.
      if (!m.killer.empty()) m.killerTier = m.killer.front() == '(' ? ser::Tier::Smoke : ser::tierOf(m.killer);
      m.outcome = !m.killer.empty() ? "killed" : applied ? "survived" : "not_exercised";
      std::cout << "[" << i + 1 << "/" << mutants.size() << "] " << m.outcome << "  " << m.id()
                << (m.killer.empty() ? "" : "  by " + m.killer) << "\n";
      std::cout.flush();
    }

    // Scores: killed / (killed + survived) per family and overall; survivors declared equivalent (--equivalent)
    // or equivalent by specification (the operator's equivalentBySpec) aside.
    struct Score {
      size_t killed = 0, survived = 0, equivalent = 0, unexercised = 0;
    };
    std::map<std::string, Score> families;
    Score total;
    std::vector<const Mutant*> survivors;
    bool ok = true;
    for (const Mutant& m : mutants) {
      const bool bySpec = !m.op->equivalentBySpec.empty();
      const bool equiv = bySpec || equivalent.count(m.id()) > 0;
      for (Score* s : {&families[m.op->family], &total}) {
        if (m.outcome == "not_run") continue;
        if (m.outcome == "not_exercised") ++s->unexercised;
        else if (bySpec) ++s->equivalent;  // killed or not: no score (a kill is a finding, below)
        else if (m.outcome == "killed") ++s->killed;
        else if (equiv) ++s->equivalent;
        else ++s->survived;
      }
      if (m.outcome == "survived") survivors.push_back(&m);
      if (m.outcome == "killed" && bySpec) {
        // Not a score: a case that depends on what the specification leaves free, or a driver whose results
        // depend on it.
        std::cout << "equivalent by specification but killed (" << m.op->equivalentBySpec << "): " << m.id()
                  << " by " << m.killer << ": " << m.message << "\n";
        ok = false;
      } else if (m.outcome == "killed" && equiv && equivalent.at(m.id()).rfind("either", 0) != 0) {
        std::cout << "declared equivalent but killed (remove it from " << equivalentFile << "): " << m.id() << "\n";
        ok = false;
      }
      if (m.outcome == "not_exercised" || m.outcome == "not_run") ok = false;
    }
    const auto pct = [](const Score& s) {
      const size_t n = s.killed + s.survived;
      return n ? 100.0 * s.killed / n : 100.0;
    };
    std::cout << "\nmutation score per operator family (killed / (killed + survived), equivalents aside):\n";
    char line[256];
    for (const auto& [family, s] : families) {
      std::snprintf(line, sizeof line, "  %-22s %4zu killed %4zu survived %4zu equivalent %4zu not exercised  %6.1f%%\n",
                    family.c_str(), s.killed, s.survived, s.equivalent, s.unexercised, pct(s));
      std::cout << line;
    }
    std::snprintf(line, sizeof line, "  %-22s %4zu killed %4zu survived %4zu equivalent %4zu not exercised  %6.1f%%\n",
                  "overall", total.killed, total.survived, total.equivalent, total.unexercised, pct(total));
    std::cout << line;
    // The trade (README, "Tiers"): of the mutants this run scores, those a smaller tier's cases kill.
    std::map<ser::Tier, size_t> killedByTier;
    for (ser::Tier t : {ser::Tier::Smoke, ser::Tier::Default, ser::Tier::Full})
      if (t <= caseTier) killedByTier[t] = 0;
    for (const Mutant& m : mutants)
      if (m.outcome == "killed" && m.op->equivalentBySpec.empty())
        for (ser::Tier t : {ser::Tier::Smoke, ser::Tier::Default, ser::Tier::Full})
          if (m.killerTier <= t && t <= caseTier) ++killedByTier[t];
    std::cout << "mutation score by tier of the cases (the same " << total.killed + total.survived << " scored mutants):\n";
    for (const auto& [t, killed] : killedByTier) {
      std::snprintf(line, sizeof line, "  %-22s %4zu killed  %6.1f%%\n", ser::tierName(t), killed,
                    total.killed + total.survived ? 100.0 * killed / (total.killed + total.survived) : 100.0);
      std::cout << line;
    }
    if (!survivors.empty()) std::cout << "survivors:\n";
    for (const Mutant* m : survivors) {
      auto it = equivalent.find(m->id());
      if (!m->op->equivalentBySpec.empty())
        std::cout << "  " << m->id() << "  # equivalent by specification: " << m->op->equivalentBySpec << "\n";
      else
        std::cout << "  " << m->id() << (it == equivalent.end() ? "  (not explained)" : "  # " + it->second) << "\n";
      if (it == equivalent.end() && m->op->equivalentBySpec.empty()) ok = false;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (gStopSignal) {
      const size_t notRun = std::count_if(mutants.begin(), mutants.end(), [](const Mutant& m) { return m.outcome == "not_run"; });
      std::cout << "stopped by signal " << gStopSignal << ": " << notRun << " mutants not run (the scores above are of the "
                << mutants.size() - notRun << " that ran)\n";
    }
    std::cout << mutants.size() << " mutants, " << cases.size() << " cases, " << invalid << " invalid, "
              << static_cast<int>(seconds + 0.5) << " s\n";

    if (!json.empty()) {
      nlohmann::json j;
      j["device"] = deviceName;
      j["tier"] = tier;
      j["filter"] = filter;
      j["modules"] = modules;
      j["operators"] = operators;
      j["cases"] = cases.size();
      j["invalid_mutants"] = invalid;
      j["seconds"] = seconds;
      for (const Mutant& m : mutants)
        j["mutants"].push_back({{"id", m.id()}, {"module", m.module}, {"family", m.op->family},
                                {"operator", m.op->name}, {"site", m.site}, {"outcome", m.outcome},
                                {"equivalent", !m.op->equivalentBySpec.empty()
                                                   ? "by specification: " + m.op->equivalentBySpec
                                                   : equivalent.count(m.id()) ? equivalent.at(m.id()) : ""},
                                {"killed_by", m.killer}, {"message", m.message}});
      for (const auto& [family, s] : families)
        j["families"][family] = {{"killed", s.killed}, {"survived", s.survived}, {"equivalent", s.equivalent},
                                 {"not_exercised", s.unexercised}, {"score", pct(s)}};
      j["score"] = pct(total);
      for (const auto& [t, killed] : killedByTier)
        j["score_by_tier"][ser::tierName(t)] = total.killed + total.survived ? 100.0 * killed / (total.killed + total.survived) : 100.0;
      std::ofstream out(json);
      out << j.dump(2) << "\n";
      if (!out) {
        std::cerr << "ser-mutate: cannot write " << json << "\n";
        return 5;
      }
    }
    if (gStopSignal) return 128 + gStopSignal;
    return expectKilled && !ok ? 1 : 0;
  } catch (const ser::NoDeviceError& e) {
    std::cerr << "ser-mutate: no Vulkan device: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "ser-mutate: error: " << e.what() << "\n";
    return 5;
  }
}

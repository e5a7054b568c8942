#include "tools/mutate/score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include "framework/core/filter.h"

namespace ser::mutation {

namespace {

constexpr Tier kTiers[] = {Tier::Smoke, Tier::Default, Tier::Full};

std::string row(const std::string& name, const Score& s) {
  char line[256];
  std::snprintf(line, sizeof line, "  %-22s %5zu killed %5zu survived %5zu equivalent %4zu not exercised  %6.1f%%\n",
                name.c_str(), s.killed, s.survived, s.equivalent, s.unexercised, s.percent());
  return line;
}

std::string equivalenceOf(const Mutant& m, const Equivalents& equivalent) {
  if (!m.op->equivalentBySpec.empty()) return "by specification: " + m.op->equivalentBySpec;
  const std::string* why = equivalent.why(m);
  return why ? *why : "";
}

}  // namespace

Equivalents::Equivalents(const std::string& path) : path_(path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t hash = line.find(" #");
    std::string entry = line.substr(0, hash);
    while (!entry.empty() && (entry.back() == ' ' || entry.back() == '\t')) entry.pop_back();
    if (entry.empty()) continue;
    std::string why = hash == std::string::npos ? "" : line.substr(line.find_first_not_of(" #", hash));
    if (entry.find('*') != std::string::npos) rules_.emplace_back(entry, why);
    else ids_[entry] = why;
  }
}

const std::string* Equivalents::why(const Mutant& m) const {
  const auto it = ids_.find(m.id());
  if (it != ids_.end()) return &it->second;
  const std::string key = m.key(), id = m.id();
  for (const auto& [pattern, why] : rules_)
    if (wildcardMatch(pattern, key) || wildcardMatch(pattern, id)) return &why;
  return nullptr;
}

Tier killerTierOf(const std::string& killer) { return killer.front() == '(' ? Tier::Smoke : tierOf(killer); }

Interval wilson95(size_t killed, size_t n) {
  if (n == 0) return {0.0, 100.0};
  const double z = 1.959963984540054, p = static_cast<double>(killed) / n, z2n = z * z / n;
  const double center = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4 * n)) / (1 + z2n);
  return {100.0 * std::max(0.0, center - half), 100.0 * std::min(1.0, center + half)};
}

RecordedRuns loadRuns(const std::vector<std::string>& paths) {
  RecordedRuns out;
  std::set<std::string> ids;
  std::vector<std::pair<size_t, size_t>> ranges;  // [from, examined) of each part
  for (const std::string& path : paths) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    nlohmann::json run;
    try {
      run = nlohmann::json::parse(in);
      if (out.first.is_null()) out.first = run;
      for (const char* key : {"seed", "candidates", "tier", "filter", "modules", "operators"})
        if (run.value(key, nlohmann::json()) != out.first.value(key, nlohmann::json()))
          throw std::runtime_error(std::string("its ") + key + " differs from " + paths.front() + "'s: not parts of one run");
      ranges.emplace_back(run.value("from", size_t{0}), run.value("examined", size_t{0}));
      for (const auto& m : run.at("mutants")) {
        const std::string op = m.at("family").get<std::string>() + ":" + m.at("operator").get<std::string>();
        const auto it = std::find_if(allOperators().begin(), allOperators().end(), [&](const Operator& o) { return o.id() == op; });
        if (it == allOperators().end()) throw std::runtime_error("unknown operator " + op);
        Mutant x{m.at("module"), &*it, m.at("site").get<size_t>(), m.at("outcome")};
        x.killer = m.value("killed_by", "");
        x.warnedBy = m.value("warned_by", "");
        x.warning = m.value("warning", "");
        x.message = m.value("message", "");
        x.function = m.value("function", "");
        x.what = m.value("what", "");
        if (!x.killer.empty()) x.killerTier = killerTierOf(x.killer);
        if (!ids.insert(x.id()).second) throw std::runtime_error("mutant " + x.id() + " is in another part too");
        out.mutants.push_back(std::move(x));
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path + ": not a ser-mutate --json file: " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }
  std::sort(ranges.begin(), ranges.end());
  for (const auto& [from, to] : ranges)
    if (from <= out.examined) out.examined = std::max(out.examined, to);
  const size_t candidates = out.first.value("candidates", size_t{0});
  out.complete = candidates > 0 && out.examined >= candidates;
  return out;
}

Scores score(const std::vector<Mutant>& mutants, const Equivalents& equivalent, Tier caseTier) {
  Scores s;
  for (Tier t : kTiers)
    if (t <= caseTier) s.killedByTier[t] = 0;
  for (const Mutant& m : mutants) {
    const bool bySpec = !m.op->equivalentBySpec.empty();
    const bool declared = equivalent.why(m) != nullptr;
    if (m.outcome == "not_run" || m.outcome == "not_exercised") s.complete = false;
    if (m.outcome != "not_run")
      for (Score* sc : {&s.families[m.op->family], &s.total}) {
        if (m.outcome == "not_exercised") ++sc->unexercised;
        else if (bySpec) ++sc->equivalent;  // killed or not: no score (a kill is a finding, below)
        else if (m.outcome == "killed") ++sc->killed;
        else if (declared) ++sc->equivalent;
        else ++sc->survived;
      }
    if (m.outcome == "survived") {
      s.survivors.push_back(&m);
      if (!bySpec && !declared) s.explained = false;
    }
    if (m.outcome == "killed" && bySpec) {
      // A case that depends on what the specification leaves free, or a driver whose results depend on it.
      s.findings.push_back("equivalent by specification but killed (" + m.op->equivalentBySpec + "): " + m.id() +
                           " by " + m.killer + ": " + m.message);
    } else if (m.outcome == "killed" && equivalent.listed(m) && equivalent.why(m)->rfind("either", 0) != 0) {
      s.findings.push_back("declared equivalent but killed (remove it from " + equivalent.path() + "): " + m.id());
    }
    if (m.outcome == "killed" && !bySpec)
      for (Tier t : kTiers)
        if (m.killerTier <= t && t <= caseTier) ++s.killedByTier[t];
  }
  return s;
}

void printScores(std::ostream& out, const Scores& s, const Equivalents& equivalent) {
  out << "\nmutation score per operator family (killed / (killed + survived), equivalents aside):\n";
  for (const auto& [family, sc] : s.families) out << row(family, sc);
  out << row("overall", s.total);
  const size_t n = s.total.killed + s.total.survived;
  out << "mutation score by tier of the cases (the same " << n << " scored mutants):\n";
  for (const auto& [t, killed] : s.killedByTier) {
    char line[128];
    std::snprintf(line, sizeof line, "  %-22s %5zu killed  %6.1f%%\n", tierName(t), killed, n ? 100.0 * killed / n : 100.0);
    out << line;
  }
  if (!s.survivors.empty()) out << "survivors:\n";
  size_t warned = 0, unexplainedWarned = 0;
  for (const Mutant* m : s.survivors) {
    const std::string why = equivalenceOf(*m, equivalent);
    out << "  " << m->key() << (why.empty() ? "  (not explained)" : "  # " + why)
        << (m->warnedBy.empty() ? "" : "  [warned: " + m->warning.substr(0, m->warning.find(':')) + " by " + m->warnedBy + "]") << "\n";
    warned += !m->warnedBy.empty();
    unexplainedWarned += !m->warnedBy.empty() && why.empty();
  }
  if (warned)
    out << warned << " survivors were seen at a warning's strength (CompatibilityWarning or QualityWarning: a check "
        << "whose source is D3D12, a reading or a quality, not counted as a kill), " << unexplainedWarned << " of them not explained\n";
  for (const std::string& f : s.findings) out << f << "\n";
}

nlohmann::json scoresJson(const std::vector<Mutant>& mutants, const Scores& s, const Equivalents& equivalent) {
  nlohmann::json j;
  j["mutants"] = nlohmann::json::array();
  for (const Mutant& m : mutants)
    j["mutants"].push_back({{"id", m.id()}, {"module", m.module}, {"family", m.op->family}, {"operator", m.op->name},
                            {"site", m.site}, {"function", m.function}, {"what", m.what}, {"outcome", m.outcome}, {"equivalent", equivalenceOf(m, equivalent)},
                            {"killed_by", m.killer}, {"message", m.message}, {"warned_by", m.warnedBy},
                            {"warning", m.warning}});
  for (const auto& [family, sc] : s.families)
    j["families"][family] = {{"killed", sc.killed}, {"survived", sc.survived}, {"equivalent", sc.equivalent},
                             {"not_exercised", sc.unexercised}, {"score", sc.percent()}};
  j["score"] = s.total.percent();
  const size_t n = s.total.killed + s.total.survived;
  for (const auto& [t, killed] : s.killedByTier) j["score_by_tier"][tierName(t)] = n ? 100.0 * killed / n : 100.0;
  j["findings"] = s.findings;
  return j;
}

}  // namespace ser::mutation

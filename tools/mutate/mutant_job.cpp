#include "tools/mutate/mutant_job.h"

#include <sys/wait.h>

#include <memory>
#include <set>
#include <sstream>

#include "framework/core/session.h"
#include "framework/shader/compiler.h"

namespace ser::mutation {

namespace {

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

}  // namespace

std::string mutantJob(size_t index, const Mutant& m, const Discovery& d, const std::vector<size_t>& order) {
  const std::vector<size_t>& uses = d.moduleCases.at(m.module);
  const std::set<size_t> usesSet(uses.begin(), uses.end());
  const size_t op = static_cast<size_t>(m.op - allOperators().data());
  std::string line = std::to_string(index) + "\t" + std::to_string(op) + "\t" + std::to_string(m.site) + "\t" + m.module + "\t";
  for (size_t c : order)
    if (usesSet.count(c)) line += std::to_string(c) + " ";
  return line;
}

size_t mutantIndex(const JobEnd& end) { return std::stoul(end.job.substr(0, end.job.find('\t'))); }

JobRunner mutantRunner(const Discovery& d, const WorkerDevice& device, bool keepGoing) {
  auto vk = std::make_shared<WorkerVulkan>(device);
  return [vk, &d, keepGoing](const std::string& job, std::ostream& out) {
    std::vector<std::string> field;
    std::istringstream fields(job);
    for (std::string f; std::getline(fields, f, '\t');) field.push_back(f);
    const Mutant m{field.at(3), &allOperators().at(std::stoul(field.at(1))), std::stoul(field.at(2))};
    const std::vector<uint32_t> mutated = *apply(d.modules.at(m.module), *m.op, m.site);
    std::istringstream in(field.size() > 4 ? field[4] : "");
    size_t applied = 0;
    setSpirvHook([&](std::string_view name, std::vector<uint32_t>& spirv) {
      if (name == m.module) spirv = mutated, ++applied;
    });
    {
      Session session(vk->info);
      for (size_t c; in >> c;) {
        out << "case " << c << std::endl;
        const Result r = runCase(session, *d.cases[c]);
        if (r.status == Status::CompatibilityWarning || r.status == Status::QualityWarning)
          out << "warned " << c << "\t" << statusName(r.status) << ": " << firstLine(r.message) << std::endl;
        if (!isFailure(r.status)) continue;
        out << "killed " << c << "\t" << statusName(r.status) << ": " << firstLine(r.message) << std::endl;
        if (!keepGoing) break;
      }
    }
    setSpirvHook(nullptr);
    out << "applied " << applied << std::endl;
  };
}

void readOutcome(const JobEnd& end, const Discovery& d, Mutant& m) {
  m.killer.clear();
  m.message.clear();
  m.warnedBy.clear();
  m.warning.clear();
  size_t applied = 0;
  std::string running;
  std::istringstream lines(end.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("case ", 0) == 0) running = d.cases[std::stoul(line.substr(5))]->name;
    if (line.rfind("applied ", 0) == 0) applied = std::stoul(line.substr(8));
    if (line.rfind("warned ", 0) == 0 && m.warnedBy.empty()) {
      const size_t tab = line.find('\t');
      m.warnedBy = d.cases[std::stoul(line.substr(7, tab - 7))]->name;
      m.warning = line.substr(tab + 1);
    }
    if (line.rfind("killed ", 0) == 0 && m.killer.empty()) {
      const size_t tab = line.find('\t');
      m.killer = d.cases[std::stoul(line.substr(7, tab - 7))]->name;
      m.message = line.substr(tab + 1);
    }
  }
  if (end.death && m.killer.empty()) {
    m.killer = running.empty() ? "(before any case)" : running;
    m.message = end.timedOut ? "Timeout" : "Crash: wait status " + std::to_string(*end.death);
  }
  if (!m.killer.empty()) m.killerTier = killerTierOf(m.killer);
  m.outcome = !m.killer.empty() ? "killed" : applied ? "survived" : "not_exercised";
}

}  // namespace ser::mutation

#include "tools/mutate/discovery.h"

#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "framework/core/session.h"
#include "framework/shader/compiler.h"
#include "runner/stop_signal.h"
#include "tools/mutate/workers.h"

namespace ser::mutation {

namespace {

bool stopping() { return stopSignal() != 0; }

}  // namespace

ValidationMode validationMode(const std::string& v) {
  return v == "on" ? ValidationMode::Required : v == "off" ? ValidationMode::Off : ValidationMode::Auto;
}

std::string deviceName(const std::string& validation, const std::string& device, unsigned timeout) {
  std::string name, missing;
  runWorkers(
      {1, static_cast<double>(timeout)},
      [&]() -> JobRunner {
        std::shared_ptr<WorkerVulkan> vk;
        std::string why;
        try {
          vk = std::make_shared<WorkerVulkan>(validation, device);
        } catch (const NoDeviceError& e) {
          why = e.what();
        }
        return [vk, why](const std::string&, std::ostream& out) {
          out << (vk ? "device " + vk->info.name : "none " + why) << std::endl;
        };
      },
      [n = 0]() mutable -> std::optional<std::string> { return n++ ? std::nullopt : std::optional<std::string>("name"); },
      [&](const JobEnd& e) {
        const std::string line = e.output.substr(0, e.output.find('\n'));
        (line.rfind("device ", 0) == 0 ? name : missing) = line.substr(line.find(' ') + 1);
      },
      stopping);
  if (name.empty()) throw NoDeviceError(missing);
  return name;
}

// A job is "BEGIN END" (a slice of `selected`); a worker answers per case "case INDEX\tSTATUS\tMODULE..."
// and "module {json}" for each module it has not sent yet.
Discovery discover(const std::vector<const Case*>& selected, unsigned jobs, unsigned timeout,
                   const std::string& validation, const std::string& device) {
  const size_t slices = jobs <= 1 ? 1 : std::min<size_t>(selected.size(), jobs * 4);
  size_t handed = 0;
  std::map<size_t, std::pair<std::string, std::vector<std::string>>> results;  // index -> status, modules
  std::map<std::string, std::vector<uint32_t>> modules;
  runWorkers(
      {jobs, static_cast<double>(timeout)},
      [&]() -> JobRunner {
        auto vk = std::make_shared<WorkerVulkan>(validation, device);
        auto sent = std::make_shared<std::set<std::string>>();
        return [vk, sent, &selected](const std::string& job, std::ostream& out) {
          std::istringstream in(job);
          size_t begin = 0, end = 0;
          in >> begin >> end;
          Session session(vk->info);
          setSpirvHook([&](std::string_view name, std::vector<uint32_t>& spirv) {
            session.noteModule(std::string(name));
            if (sent->insert(std::string(name)).second)
              out << "module " << nlohmann::json{{"name", name}, {"spirv", spirv}}.dump() << "\n";
          });
          for (size_t i = begin; i < end; ++i) {
            out << "running " << i << std::endl;
            const Result r = runCase(session, *selected[i]);
            out << "case " << i << "\t" << statusName(r.status);
            for (const std::string& m : session.takeUsedModules()) out << "\t" << m;
            out << std::endl;
          }
          setSpirvHook(nullptr);
        };
      },
      [&]() -> std::optional<std::string> {
        if (handed == slices) return std::nullopt;
        const size_t b = selected.size() * handed / slices, e = selected.size() * (handed + 1) / slices;
        ++handed;
        return std::to_string(b) + " " + std::to_string(e);
      },
      [&](const JobEnd& end) {
        std::istringstream lines(end.output);
        std::string running;
        for (std::string line; std::getline(lines, line);) {
          if (line.rfind("running ", 0) == 0) running = selected[std::stoul(line.substr(8))]->name;
          if (line.rfind("module ", 0) == 0) {
            const auto j = nlohmann::json::parse(line.substr(7));
            modules.emplace(j["name"].get<std::string>(), j["spirv"].get<std::vector<uint32_t>>());
          }
          if (line.rfind("case ", 0) != 0) continue;
          std::vector<std::string> fields;
          std::istringstream f(line.substr(5));
          for (std::string field; std::getline(f, field, '\t');) fields.push_back(field);
          results[std::stoul(fields[0])] = {fields[1], {fields.begin() + 2, fields.end()}};
        }
        if (end.death)
          throw std::runtime_error("the unmutated run died in " + running + " (wait status " +
                                   std::to_string(*end.death) + "): no mutant can be scored against it");
      },
      stopping);
  if (stopping()) throw std::runtime_error("stopped by signal " + std::to_string(stopSignal()) + " during discovery");
  Discovery d;
  for (const auto& [index, result] : results) {
    const auto& [status, used] = result;
    if (status == "Pass" || status == "QualityWarning") {
      for (const std::string& m : used) d.moduleCases[m].push_back(d.cases.size());
      d.cases.push_back(selected[index]);
    } else if (status != "NotSupported") {
      d.leftOut.push_back(selected[index]->name + " (" + status + " unmutated)");
    }
  }
  for (const auto& [name, _] : d.moduleCases) d.modules[name] = modules.at(name);
  return d;
}

}  // namespace ser::mutation

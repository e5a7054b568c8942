#include "runner/merge.h"

#include <iostream>
#include <map>

#include "runner/input_error.h"
#include "runner/results_file.h"

namespace ser {

std::unique_ptr<Report> mergeResults(const std::vector<std::string>& paths) {
  std::unique_ptr<Report> report;
  std::map<std::string, std::string> from;  // case name -> "FILE:LINE" that holds it
  size_t validationErrors = 0;
  for (const auto& path : paths) {
    ResultsFile file = readResultsFile(path);
    if (file.warning) std::cerr << "ser-suite: warning: " << *file.warning << "\n";
    if (!file.header) {
      if (file.records.empty()) continue;  // a shard stopped before its device answered: nothing to add
      throwInputError(path, 1, "no run header");
    }
    if (!report) {
      report = std::make_unique<Report>(file.header->device, file.header->validation);
    } else if (file.header->device != report->device()) {
      // Shards of one run may run on several machines; the report names the first one's device.
      std::cerr << "ser-suite: note: " << path << " ran on another device than " << paths.front() << "\n";
    }
    for (auto& r : file.records) {
      const std::string here = path + ":" + std::to_string(file.lineOf[r.name]);
      if (auto [it, added] = from.emplace(r.name, here); !added)
        throwInputError(path, file.lineOf[r.name], r.name + " is also in " + it->second);
      validationErrors += r.validationErrors;
      report->add(std::move(r));
    }
  }
  if (!report) report = std::make_unique<Report>(nlohmann::json::object(), false);
  report->setValidationErrors(validationErrors);
  return report;
}

}  // namespace ser

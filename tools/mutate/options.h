// ser-mutate's command line: what to mutate (--modules, --operators), which cases run against each mutant
// (the selection ser-suite makes: --tier, --filter, --caselist), how (--jobs, --timeout, --seed, the
// limits), and what to write. --tier also presets --filter and --modules (explicit options win).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ser::mutation {

struct Options {
  std::string tier = "default";
  bool tierGiven = false;
  std::string filter, modules, operators = "*";
  std::vector<std::string> caselists;
  std::string device, validation = "off", serEmulation = "off";
  std::string json, equivalentFile;
  std::vector<std::string> rescoreFiles;
  bool list = false, expectKilled = false, keepGoing = false;
  unsigned timeout = 60, jobs = 1, seconds = 0;
  size_t maxMutants = 0, from = 0;
  uint64_t seed = 1;

  // --operators split into its patterns (on ',' only: operator names hold '-').
  std::vector<std::string> operatorPatterns() const;
};

// Parses the command line into `options`, the tier's presets filling --filter and --modules where not
// given (with a caselist, which names its cases exactly, --filter defaults to '*'). Returns the exit
// status when the program ends here: 0 after --help, kExitUsage after a usage error (printed).
std::optional<int> parseOptions(int argc, char** argv, Options& options);

}  // namespace ser::mutation

#include "runner/selection.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <xxhash.h>

#include "runner/input_error.h"

namespace ser {

Shard parseShard(const std::string& text) {
  Shard s;
  size_t slash = text.find('/'), usedI = 0, usedN = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    s.index = static_cast<unsigned>(std::stoul(text.substr(0, slash), &usedI));
    s.count = static_cast<unsigned>(std::stoul(text.substr(slash + 1), &usedN));
  } catch (const std::logic_error&) {
    usedI = 0;
  }
  if (usedI != slash || slash + 1 + usedN != text.size() || s.index < 1 || s.index > s.count)
    throw std::invalid_argument("--shard: '" + text + "' is not I/N with 1 <= I <= N (e.g. 2/4)");
  return s;
}

bool inShard(const std::string& name, const Shard& shard) {
  // XXH64 with seed 0 is fixed by its specification: the split is the same on every machine and build.
  return XXH64(name.data(), name.size(), 0) % shard.count == shard.index - 1;
}

std::vector<std::string> loadCaselist(const std::string& path, const std::vector<Case>& all) {
  std::vector<std::string> names;
  std::map<std::string, size_t> seen;
  for (const TextLine& line : readListFile(path)) {
    // allCases() is sorted by name.
    auto it = std::lower_bound(all.begin(), all.end(), line.text,
                               [](const Case& c, const std::string& n) { return c.name < n; });
    const bool known = it != all.end() && it->name == line.text;
    if (!known) throwInputError(path, line.number, "no case is named '" + line.text + "'");
    if (auto [it, added] = seen.emplace(line.text, line.number); !added)
      throwInputError(path, line.number, line.text + " is listed twice (first on line " +
                                             std::to_string(it->second) + ")");
    names.push_back(line.text);
  }
  return names;
}

}  // namespace ser

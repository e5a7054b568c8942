#include "runner/selection.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <xxhash.h>

#include "framework/core/filter.h"
#include "framework/core/input_error.h"

namespace ser {

Shard parseShard(const std::string& text) {
  // Digits only (std::stoul would take " 1", "+1" and "-1", the last wrapped), and small enough that
  // nothing wraps: unsigned is 32 bits, and 4294967297/4294967298 must not read as 1/2.
  constexpr unsigned long kMax = 1000000;
  const std::string usage = "--shard: '" + text + "' is not I/N with 1 <= I <= N (e.g. 2/4)";
  const size_t slash = text.find('/');
  const auto number = [&](const std::string& part) -> unsigned long {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument(usage);
    if (part.size() > 7 || std::stoul(part) > kMax)
      throw std::invalid_argument("--shard: '" + text + "': I and N must be at most " + std::to_string(kMax));
    return std::stoul(part);
  };
  if (slash == std::string::npos) throw std::invalid_argument(usage);
  Shard s;
  s.index = static_cast<unsigned>(number(text.substr(0, slash)));
  s.count = static_cast<unsigned>(number(text.substr(slash + 1)));
  if (s.index < 1 || s.index > s.count) throw std::invalid_argument(usage);
  return s;
}

std::string shardName(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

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
    if (!known) throwInputError(path, line.number, "no case is named '" + printable(line.text) + "'");
    if (auto [it, added] = seen.emplace(line.text, line.number); !added)
      throwInputError(path, line.number, line.text + " is listed twice (first on line " +
                                             std::to_string(it->second) + ")");
    names.push_back(line.text);
  }
  return names;
}

Selection selectCases(const SelectionFlags& flags, const Baseline& baseline, const std::vector<Case>& all) {
  std::vector<std::string> listed;
  for (const auto& path : flags.caselists) {
    auto names = loadCaselist(path, all);
    listed.insert(listed.end(), names.begin(), names.end());
  }
  std::sort(listed.begin(), listed.end());
  const CaseFilter filter(flags.filter);
  const CaseFilter gtestFilter(flags.gtestFilter.empty() ? "*" : flags.gtestFilter);
  Selection s;
  s.tier = !flags.caselists.empty() && !flags.tierGiven ? Tier::Full : parseTier(flags.tier).value();
  const std::optional<Shard> shard = flags.shard.empty() ? std::nullopt : std::optional(parseShard(flags.shard));
  for (const Case& c : all)
    if (c.tier <= s.tier && filter.matches(c.name) && gtestFilter.matches(c.name) &&
        (flags.caselists.empty() || std::binary_search(listed.begin(), listed.end(), c.name)) &&
        !baseline.skipped(c.name)) {
      s.whole.push_back(c.name);
      if (!shard || inShard(c.name, *shard)) s.cases.push_back(&c);
    }
  return s;
}

std::string noMatchMessage(const SelectionFlags& flags, Tier tier) {
  std::vector<std::string> also;
  if (!flags.caselists.empty()) also.push_back("--caselist");
  if (!flags.skips.empty()) also.push_back("--skips");
  if (!flags.shard.empty()) also.push_back("--shard " + flags.shard);
  if (flags.gtestFilter != "*" && !flags.gtestFilter.empty()) also.push_back("--gtest_filter '" + flags.gtestFilter + "'");
  std::string with;
  for (size_t i = 0; i < also.size(); ++i) with += (i == 0 ? " with " : i + 1 == also.size() ? " and " : ", ") + also[i];
  return "no case matches --filter '" + flags.filter + "' in tier " + tierName(tier) + with;
}

}  // namespace ser

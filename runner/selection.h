// Which cases a run takes, in ser-suite and ser-mutate alike: the --tier, the --filter (and GoogleTest's),
// caselist files (exact names, one per line), the baseline's skips, and --shard I/N. Shards split by a hash
// of the case name, not by position: a case stays in its shard when other cases are added or removed, so a
// farm's per-shard history stays comparable across suite versions.
#pragma once

#include <string>
#include <vector>

#include "framework/core/case.h"
#include "framework/core/tier.h"
#include "runner/baseline.h"

namespace ser {

// The selection flags as given on the command line.
struct SelectionFlags {
  std::string filter = "*";            // --filter
  std::string gtestFilter;             // --gtest_filter, or empty
  std::vector<std::string> caselists;  // --caselist FILEs: their union
  std::string tier = "default";        // --tier
  bool tierGiven = false;              // a caselist names its cases exactly: the tier narrows it only when given
  std::string shard;                   // --shard I/N, or empty
  std::string skips;                   // --skips FILE, or empty (the baseline holds its patterns)
};

struct Selection {
  Tier tier = Tier::Default;         // the tier the cases were taken from
  std::vector<const Case*> cases;    // in `all`'s order (by name)
  std::vector<std::string> whole;    // the names selected before --shard
};

// Throws InputError for an unreadable or wrong caselist, std::invalid_argument for a malformed shard.
Selection selectCases(const SelectionFlags& flags, const Baseline& baseline, const std::vector<Case>& all);

// Why nothing is selected, naming only the flags that narrowed it: "no case matches --filter 'F' in tier T
// with --caselist, --skips and --shard I/N".
std::string noMatchMessage(const SelectionFlags& flags, Tier tier);

struct Shard {
  unsigned index = 1;  // from 1, as GitLab's CI_NODE_INDEX counts
  unsigned count = 1;
};

// "I/N" with 1 <= I <= N. Throws std::invalid_argument with the message for --shard.
Shard parseShard(const std::string& text);
std::string shardName(const Shard& shard);  // "I/N"
bool inShard(const std::string& name, const Shard& shard);

// The names in a caselist file; each must name an existing case. Throws InputError ("FILE:LINE: ...").
std::vector<std::string> loadCaselist(const std::string& path, const std::vector<Case>& all);

}  // namespace ser

// Which cases a run takes: the --filter, caselist files (exact names, one per line), the baseline's skips,
// and --shard I/N. Shards split by a hash of the case name, not by position: a case stays in its shard when
// other cases are added or removed, so a farm's per-shard history stays comparable across suite versions.
#pragma once

#include <string>
#include <vector>

#include "framework/core/case.h"

namespace ser {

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

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "framework/core/case.h"

namespace ser {

namespace {

std::vector<std::pair<const char*, Family>>& families() {
  static std::vector<std::pair<const char*, Family>> list;
  return list;
}

}  // namespace

bool registerFamily(const char* name, Family family) {
  families().emplace_back(name, family);
  return true;
}

const std::vector<Case>& allCases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> all;
    for (const auto& [name, family] : families())
      for (Case& c : family()) all.push_back(std::move(c));
    std::sort(all.begin(), all.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
    for (size_t i = 1; i < all.size(); ++i)
      if (all[i].name == all[i - 1].name) throw std::logic_error("two cases are named " + all[i].name);
    return all;
  }();
  return cases;
}

}  // namespace ser

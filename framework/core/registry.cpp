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

Case::Case(CaseParams p, FeatureSet f, Support s, Modules m, Run r)
    : params(std::move(p)), name(caseName(params)), tier(tierOf(params)), features(f), supported(std::move(s)),
      modules(std::move(m)), run(std::move(r)) {}

void checkDerived(const Case& c) {
  if (c.name != caseName(c.params) || c.tier != tierOf(c.params))
    throw std::logic_error("case " + c.name + " is not named and tiered by its parameters (" + caseName(c.params) +
                           ", tier " + tierName(tierOf(c.params)) + "): make it with Case(params, ...)");
}

bool registerFamily(const char* name, Family family) {
  families().emplace_back(name, family);
  return true;
}

const std::vector<Case>& allCases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> all;
    for (const auto& [name, family] : families())
      for (Case& c : family()) {
        checkDerived(c);
        all.push_back(std::move(c));
      }
    std::sort(all.begin(), all.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
    for (size_t i = 1; i < all.size(); ++i)
      if (all[i].name == all[i - 1].name) throw std::logic_error("two cases are named " + all[i].name);
    return all;
  }();
  return cases;
}

}  // namespace ser

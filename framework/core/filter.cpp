#include "framework/core/filter.h"

namespace ser {

namespace {

std::vector<std::string> split(std::string_view s) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos <= s.size()) {
    size_t end = s.find(':', pos);
    if (end == std::string_view::npos) end = s.size();
    if (end > pos) out.emplace_back(s.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

}  // namespace

bool wildcardMatch(std::string_view p, std::string_view t) {
  // Iterative glob match with backtracking to the last '*': linear in practice, no recursion.
  size_t pi = 0, ti = 0, star = std::string_view::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) { ++pi; ++ti; }
    else if (pi < p.size() && p[pi] == '*') { star = pi++; mark = ti; }
    else if (star != std::string_view::npos) { pi = star + 1; ti = ++mark; }
    else return false;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

CaseFilter::CaseFilter(std::string_view filter) {
  const size_t dash = filter.find('-');
  positive_ = split(filter.substr(0, dash));
  if (dash != std::string_view::npos) negative_ = split(filter.substr(dash + 1));
}

bool CaseFilter::matches(std::string_view name) const {
  bool selected = positive_.empty();
  for (const auto& p : positive_) selected = selected || wildcardMatch(p, name);
  if (!selected) return false;
  for (const auto& n : negative_)
    if (wildcardMatch(n, name)) return false;
  return true;
}

}  // namespace ser

// GoogleTest-style case filters: "POS1:POS2-NEG1:NEG2", '*' any run of characters, '?' one character.
// A name is selected when it matches some positive pattern (none given: all) and no negative pattern.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ser {

class CaseFilter {
 public:
  explicit CaseFilter(std::string_view filter = "*");
  bool matches(std::string_view name) const;

 private:
  std::vector<std::string> positive_;
  std::vector<std::string> negative_;
};

bool wildcardMatch(std::string_view pattern, std::string_view text);

}  // namespace ser

#include "runner/input_error.h"

#include <cerrno>
#include <cctype>
#include <cstring>
#include <fstream>

namespace ser {

void throwInputError(const std::string& path, size_t line, const std::string& message) {
  throw InputError(path + (line ? ":" + std::to_string(line) : std::string()) + ": " + message);
}

std::vector<TextLine> readListFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throwInputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  std::vector<TextLine> lines;
  std::string text;
  for (size_t number = 1; std::getline(in, text); ++number) {
    if (const size_t hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    const size_t first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const size_t last = text.find_last_not_of(" \t\r");
    lines.push_back({number, text.substr(first, last - first + 1)});
  }
  return lines;
}

bool isCasePattern(const std::string& pattern) {
  if (pattern.empty()) return false;
  for (const char c : pattern)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '*' || c == '?')) return false;
  return true;
}

}  // namespace ser

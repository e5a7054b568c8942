#include "framework/core/input_error.h"

#include <cerrno>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace ser {

void throwInputError(const std::string& path, size_t line, const std::string& message) {
  throw InputError(path + (line ? ":" + std::to_string(line) : std::string()) + ": " + message);
}

void rejectDirectory(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throwInputError(path, 0, "is a directory, not a file");
}

std::string printable(std::string_view text, size_t limit) {
  std::string out;
  for (const char ch : text) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

std::vector<TextLine> readListFile(const std::string& path) {
  rejectDirectory(path);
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
  if (in.bad()) throwInputError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  return lines;
}

bool isCasePattern(const std::string& pattern) {
  if (pattern.empty()) return false;
  for (const char c : pattern)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '*' || c == '?')) return false;
  return true;
}

}  // namespace ser

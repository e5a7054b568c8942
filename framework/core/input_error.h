// Errors in the files a run reads (caselists, baselines, results files, expected/): the message always
// starts with "FILE:LINE: " (or "FILE: " when no line is to blame) so that a driver team can go straight to
// the line.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ser {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throwInputError(const std::string& path, size_t line, const std::string& message);

// One meaningful line of a text file: its number (from 1) and its text without surrounding blanks.
struct TextLine {
  size_t number;
  std::string text;
};

// The lines of a list file (caselist, fails, flakes, skips): blank lines and '#' comments are left out.
// Throws InputError when the file cannot be read.
std::vector<TextLine> readListFile(const std::string& path);

// Throws InputError "FILE: is a directory" when `path` names one (an ifstream would read it as empty).
void rejectDirectory(const std::string& path);

// `text` fit for a message: control and non-ASCII bytes as \xNN, cut to `limit` characters.
std::string printable(std::string_view text, size_t limit = 120);

// Whether `pattern` is a case name pattern: letters, digits, '_', '.', and the wildcards '*' and '?'.
bool isCasePattern(const std::string& pattern);

}  // namespace ser

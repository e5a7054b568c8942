// A generated program as text: what a minimised reproduction is saved as (it no longer follows from its seed),
// and read back for the replay (runner/run --fuzz-replay FILE). Lossless: floats as their bits, every field of
// every statement, the rays of every lane.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "framework/fuzz/program.h"

namespace ser::fuzz {

std::string writeProgram(const Program& p);
// Throws ProgramTextError naming the line of the first thing it cannot read.
Program readProgram(std::string_view text);

// Why the file holds no readable program (unreadable, a directory, malformed), or nothing.
std::optional<std::string> programFileError(const std::string& path);
// The program of a file programFileError accepts.
Program readProgramFile(const std::string& path);

struct ProgramTextError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ser::fuzz

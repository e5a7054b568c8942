// A generated program as text: what a minimised reproduction is saved as (it no longer follows from its seed),
// and read back for the replay (runner/run --fuzz-replay FILE). Lossless: floats as their bits, every field of
// every statement, the rays of every lane.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "framework/fuzz/program.h"

namespace ser::fuzz {

std::string writeProgram(const Program& p);
// Throws ProgramTextError naming the line of the first thing it cannot read.
Program readProgram(std::string_view text);

struct ProgramTextError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ser::fuzz

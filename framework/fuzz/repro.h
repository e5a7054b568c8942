// A minimised failing program written out so that someone without this suite's build can read it and anyone with
// it can replay it: <stem>.rgen (the compiled form's ray-generation shader, includes expanded: glslangValidator
// compiles it alone; the closest-hit and miss shaders are shaders/fuzz_triangle.rchit, fuzz_sphere.rchit and
// fuzz.rmiss), <stem>.program (the program, program_text.h), <stem>.original.program (before minimisation) and
// <stem>.expected.txt (what the reference model expects where the implementation differed, each with its source,
// and the replay command).
#pragma once

#include <string>
#include <vector>

#include "framework/core/case_params.h"
#include "framework/core/status.h"
#include "framework/fuzz/program.h"

namespace ser::fuzz {

// The fuzz.rgen text of p in d, includes expanded.
std::string standaloneGlsl(const Program& p, Dialect d);
// The command that replays a written program in d.
std::string replayCommand(const std::string& programFile, Dialect d);

// Writes the four files as dir/<dialect>.seed_<n>.*; returns their paths. Throws std::runtime_error (naming the
// file) when one cannot be written: nothing is left half written under its final name.
std::vector<std::string> writeReproduction(const std::string& dir, const Program& minimised, const Program& original,
                                           Dialect d, const Result& minimisedVerdict, const std::string& howMinimised);

}  // namespace ser::fuzz

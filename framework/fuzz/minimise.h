// Reducing a failing generated program to a small one that still fails (GraphicsFuzz's and C-Reduce's greedy
// reduction, on the typed statement tree rather than on text): statements deleted, ifs and loops replaced by
// their bodies, loops cut to one iteration, hints and operands made constants. Each round tries every such
// candidate of the current program at once (stillFails runs them, one dispatch for the interpreted form) and
// keeps the first that still fails; it ends when none does.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "framework/fuzz/program.h"

namespace ser::fuzz {

// For each candidate, whether it still fails as the original did.
using StillFails = std::function<std::vector<bool>(const std::vector<Program>&)>;

struct MinimiseStats {
  uint32_t rounds = 0;
  uint64_t candidates = 0;
  size_t statementsBefore = 0, statementsAfter = 0;
};

Program minimise(const Program& failing, const StillFails& stillFails, MinimiseStats* stats = nullptr);

// Every candidate one edit away from p (renumbered), in the order minimise prefers them.
std::vector<Program> candidates(const Program& p);
// p with its ray slots and output words made consecutive again after statements were removed or loops cut,
// each remaining trace keeping the rays (every lane's) it had: statements' ray/word fields and loops' body sizes
// are read as p's before the edit (its rays and raysPerLane).
Program renumber(const Program& p);
// Statements, nested ones included.
size_t statementCount(const std::vector<Stmt>& body);

}  // namespace ser::fuzz

// --rescore FILE...: the scores of runs' --json again, with the current --equivalent rules (what counts as
// equivalent is analysis; which mutants a run killed is measurement, kept as it was). Several files are
// the parts of one run continued with --from (same seed and candidates): together they are complete when
// their candidate ranges cover every candidate. No device.
#pragma once

#include "tools/mutate/options.h"
#include "tools/mutate/score.h"

namespace ser::mutation {

// Prints the scores and writes --json. Returns the exit status (0); throws on an unreadable run file.
int rescore(const Options& options, const Equivalents& equivalent);

}  // namespace ser::mutation

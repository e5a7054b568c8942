// --merge: the results files of a run's shards (each --results FILE) made into one report, so that a farm
// that spread the suite over many machines gets one JSON/JUnit/HTML report and one verdict.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runner/report.h"

namespace ser {

// Throws InputError: a malformed file, or a case that two files both hold ("FILE:LINE: ..."). What the
// headers promise and the files lack (cases of a cut-off run, a shard I/N not given, a file with no run)
// goes into the report's incomplete() list.
std::unique_ptr<Report> mergeResults(const std::vector<std::string>& paths);

}  // namespace ser

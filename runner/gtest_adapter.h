// Registers each selected case as a GoogleTest test (suite = name up to the last dot, test = the rest, so
// the GoogleTest full name is exactly the case name) and runs them, feeding each result to the Report.
#pragma once

#include <vector>

#include "framework/core/case.h"
#include "runner/report.h"

namespace ser {

class Session;

void runWithGoogleTest(Session& session, const std::vector<const Case*>& cases, Report& report);

}  // namespace ser

// The HTML report (--html DIR): DIR/index.html, one page with no outside resources (styles inline, pictures
// as data: URIs): counts per status, the baseline's verdicts, and per case its status, time, message, what
// it printed and, for image-shaped outputs, expected, got and difference pictures (png_image.h).
#pragma once

#include <string>

#include "runner/baseline.h"
#include "runner/report.h"

namespace ser {

std::string htmlReport(const Report& report, const Baseline* baseline);
// Creates DIR if needed. Returns false when the page cannot be written.
bool writeHtml(const std::string& dir, const Report& report, const Baseline* baseline);

}  // namespace ser

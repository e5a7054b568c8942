#include "framework/compare/error_stats.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

namespace ser {

double floatUlps(double expected, double got) {
  const float e = static_cast<float>(std::fabs(expected));
  const double ulp = e == 0 ? std::numeric_limits<float>::denorm_min()
                            : double(std::nextafter(e, std::numeric_limits<float>::infinity())) - double(e);
  return std::fabs(got - expected) / ulp;
}

void ErrorStats::add(const std::string& field, double expected, double got, double tolerance) {
  FieldError& f = fields_[field];
  const double abs = std::fabs(got - expected);
  ++f.samples;
  f.maxUlps = std::max(f.maxUlps, floatUlps(expected, got));
  if (abs >= f.maxAbs) {
    f.maxAbs = abs;
    f.toleranceAtMax = tolerance;
  }
  if (tolerance > 0) f.maxRatio = std::max(f.maxRatio, abs / tolerance);
}

void ErrorStats::merge(const ErrorStats& other) {
  for (const auto& [name, o] : other.fields_) {
    FieldError& f = fields_[name];
    if (o.maxAbs >= f.maxAbs) {
      f.maxAbs = o.maxAbs;
      f.toleranceAtMax = o.toleranceAtMax;
    }
    f.maxUlps = std::max(f.maxUlps, o.maxUlps);
    f.maxRatio = std::max(f.maxRatio, o.maxRatio);
    f.samples += o.samples;
  }
}

std::string ErrorStats::summary() const {
  std::string out;
  for (const auto& [name, f] : fields_) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s %.2g (%.1f ulp, %.0f%% of tolerance)", out.empty() ? "" : "; ",
                  name.c_str(), f.maxAbs, f.maxUlps, 100 * f.maxRatio);
    out += buf;
  }
  return out;
}

nlohmann::json ErrorStats::json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, f] : fields_)
    j[name] = {{"max_abs", f.maxAbs}, {"max_ulps", f.maxUlps}, {"max_ratio_to_tolerance", f.maxRatio},
               {"tolerance_at_max", f.toleranceAtMax}, {"samples", f.samples}};
  return j;
}

}  // namespace ser

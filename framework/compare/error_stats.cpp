#include "framework/compare/error_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

namespace ser {

double floatUlpAt(double scale) {
  const float s = static_cast<float>(std::min(std::fabs(scale), double(std::numeric_limits<float>::max())));
  if (s < std::numeric_limits<float>::min()) return double(std::numeric_limits<float>::denorm_min());
  return double(std::nextafter(s, std::numeric_limits<float>::infinity())) - double(s);
}

double floatUlps(double expected, double got, double scale) {
  return std::fabs(got - expected) / floatUlpAt(std::max(std::fabs(scale), std::fabs(expected)));
}

void ErrorStats::add(const std::string& field, double expected, double got, double tolerance, double scale) {
  // An infinite bound (a grazing triangle: any value is acceptable) says nothing about precision, and its
  // expected value may be infinite itself.
  if (std::isinf(tolerance) || !std::isfinite(expected)) return;
  FieldError& f = fields_[field];
  const double abs = std::fabs(got - expected);
  const double s = std::max(std::fabs(scale), std::fabs(expected));
  ++f.samples;
  f.maxAbs = std::max(f.maxAbs, abs);
  f.maxUlps = std::max(f.maxUlps, floatUlps(expected, got, s));
  if (s > 0) f.maxRelative = std::max(f.maxRelative, abs / s);
  const double ratio = tolerance > 0 ? abs / tolerance : (abs > 0 ? std::numeric_limits<double>::infinity() : 0);
  if (ratio >= f.maxRatio) {
    f.maxRatio = ratio;
    f.toleranceAtMax = tolerance;
    f.absAtMaxRatio = abs;
  }
}

void ErrorStats::merge(const ErrorStats& other) {
  for (const auto& [name, o] : other.fields_) {
    FieldError& f = fields_[name];
    f.maxAbs = std::max(f.maxAbs, o.maxAbs);
    f.maxUlps = std::max(f.maxUlps, o.maxUlps);
    f.maxRelative = std::max(f.maxRelative, o.maxRelative);
    if (o.maxRatio >= f.maxRatio) {
      f.maxRatio = o.maxRatio;
      f.toleranceAtMax = o.toleranceAtMax;
      f.absAtMaxRatio = o.absAtMaxRatio;
    }
    f.samples += o.samples;
  }
}

std::string ErrorStats::summary() const {
  std::string out;
  for (const auto& [name, f] : fields_) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s%s %.2g (%.1f ulp, rel %.2g, %.0f%% of tolerance)", out.empty() ? "" : "; ",
                  name.c_str(), f.maxAbs, f.maxUlps, f.maxRelative, 100 * f.maxRatio);
    out += buf;
  }
  return out;
}

nlohmann::json ErrorStats::json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, f] : fields_)
    j[name] = {{"max_abs", f.maxAbs},
               {"max_ulps", f.maxUlps},
               {"max_relative", f.maxRelative},
               {"max_ratio_to_tolerance", f.maxRatio},
               {"tolerance_at_max_ratio", f.toleranceAtMax},
               {"abs_at_max_ratio", f.absAtMaxRatio},
               {"samples", f.samples}};
  return j;
}

}  // namespace ser

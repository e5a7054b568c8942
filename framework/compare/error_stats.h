// The largest error actually observed per field against the reference, next to its tolerance: what a run
// reports so that tolerances can be judged against real drivers (too loose, too tight).
#pragma once

#include <map>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace ser {

struct FieldError {
  double maxAbs = 0;        // largest |got - expected|
  double maxUlps = 0;       // ... in float ULPs of the expected value
  double maxRatio = 0;      // largest |got - expected| / tolerance (<= 1 inside the bound)
  double toleranceAtMax = 0;
  size_t samples = 0;
};

class ErrorStats {
 public:
  void add(const std::string& field, double expected, double got, double tolerance);
  void merge(const ErrorStats& other);
  const std::map<std::string, FieldError>& fields() const { return fields_; }
  // "t 2.4e-07 (0.3 ulp, 2% of tolerance); ..." in field order.
  std::string summary() const;
  nlohmann::json json() const;

 private:
  std::map<std::string, FieldError> fields_;
};

// Distance in units of the float spacing at |expected| (ULP of float(expected)).
double floatUlps(double expected, double got);

}  // namespace ser

// The largest error actually observed per field against the reference, next to its tolerance: what a run
// reports so that tolerances can be judged against real drivers (too loose, too tight).
//
// Each sample carries the field's magnitude scale: the size of the quantity the component belongs to
// (framework/reference/hit_fields.h: |t| for t, 1 for barycentrics and unit normals, the max norm of a
// vector, the largest entry of a matrix's 3x3 part or of its translation column). ULPs and relative errors
// are measured against that scale, not against the component itself: a component that is exactly 0 (an axis-aligned direction, an off-diagonal matrix
// entry, a barycentric on an edge) would otherwise turn a 1e-8 error into millions of "ULPs" of the
// smallest denormal, and a float implementation's error in it is set by the size of the values it was
// computed from, which is the scale.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace ser {

struct FieldError {
  double maxAbs = 0;          // largest |got - expected|
  double maxUlps = 0;         // largest |got - expected| / ulp(scale), in float ULPs of the field's scale
  double maxRelative = 0;     // largest |got - expected| / scale
  double maxRatio = 0;        // largest |got - expected| / tolerance (<= 1 inside the bound)
  double toleranceAtMax = 0;  // the tolerance of the sample with the largest ratio to its tolerance
  double absAtMaxRatio = 0;   // ... and that sample's error
  size_t samples = 0;
};

class ErrorStats {
 public:
  // scale: the field's magnitude scale (see above); |expected| is used when it is larger. Samples with an
  // infinite tolerance or a non-finite expected value are not recorded.
  void add(const std::string& field, double expected, double got, double tolerance, double scale);
  void merge(const ErrorStats& other);
  const std::map<std::string, FieldError>& fields() const { return fields_; }
  // "t 2.4e-07 (0.3 ulp, rel 1.2e-08, 2% of tolerance); ..." in field order.
  std::string summary() const;
  nlohmann::json json() const;

 private:
  std::map<std::string, FieldError> fields_;
};

// The float spacing at `scale`: ulp(float(|scale|)); the smallest normal float's spacing (2^-149 is the
// denormal step, but scales that small never occur in the suite) for a scale of 0.
double floatUlpAt(double scale);

// |got - expected| in ULPs of `scale` (floatUlpAt).
double floatUlps(double expected, double got, double scale);

}  // namespace ser

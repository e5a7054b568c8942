// How far a float32 implementation's values may be from the reference's double ones, per field, derived
// in ERROR_ANALYSIS.md from the magnitudes of the inputs and the operations an implementation performs.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x3.hpp>
#include <glm/vec3.hpp>

#include "framework/reference/hit_record.h"
#include "framework/scene/scene.h"

namespace ser {

// Absolute bounds, per component. Integer fields (indices, hit kind, SBT index) are always exact.
struct Tolerances {
  double t = 0;
  std::array<double, 4> attributes{};  // barycentrics (u, v) or the sphere normal (x, y, z)
  glm::dvec3 objectOrigin{0};
  glm::dvec3 objectDirection{0};
  glm::dmat4x3 objectToWorld{0.0};
  glm::dmat4x3 worldToObject{0.0};
};

// The bounds for `expected`, one of traceReference(scene, ray).acceptable. A miss has no float fields: all
// zero. Throws std::out_of_range if `expected` names a primitive the scene lacks.
Tolerances tolerancesFor(const Scene& scene, const Ray& ray, const HitRecord& expected);

// Whether `got` is `expected` within `tol` (the fields of hit_fields.h): hit/miss, the miss index of two
// misses, every index of two hits exactly and every float component within its bound (attributes up to
// expected.attributeCount). On mismatch, when why is given, it receives every mismatching component as
// "name: expected E, got G (tolerance T)" (hit_fields.h's names), joined by "; ".
bool matches(const HitRecord& expected, const HitRecord& got, const Tolerances& tol, std::string* why);

// The first of `outcomes` that `got` matches within its bound (tolerances[k] for outcomes[k]). On failure
// why lists, per outcome, the reason it did not match ("outcome 0: ... | outcome 1: ...").
std::optional<size_t> firstMatch(const std::vector<HitRecord>& outcomes, const std::vector<Tolerances>& tolerances,
                                 const HitRecord& got, std::string* why);

// Whether `got` matches any acceptable outcome of `outcome` (traceReference(scene, ray)), with the bounds
// of tolerancesFor: firstMatch.
bool matchesAny(const Scene& scene, const Ray& ray, const RayOutcome& outcome, const HitRecord& got,
                std::string* why);

}  // namespace ser

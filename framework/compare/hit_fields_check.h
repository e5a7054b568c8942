// A hit's float fields (framework/reference/hit_fields.h) against the reference, component by component:
// the check within each field's bound and the error statistics on its magnitude scale, written once for
// the scene cases and the hit-object getters.
#pragma once

#include <cstddef>

#include "framework/compare/error_stats.h"
#include "framework/compare/expectations.h"
#include "framework/reference/hit_fields.h"

namespace ser {

// Records each component's error against `want`'s value, on the field's scale.
template <typename T>
void addFieldErrors(ErrorStats& stats, const FloatField<T>& f, const HitRecord& want, const HitRecord& got,
                    const Tolerances& tol) {
  const T& e = want.*f.member;
  for (size_t k = 0; k < componentsOf(f, want); ++k)
    stats.add(statisticsName(f, want), component(e, k), component(got.*f.member, k), component(tol.*f.tolerance, k),
              errorScale(f, e, k));
}

// Every float field of a hit (nothing for a miss).
inline void addHitErrors(ErrorStats& stats, const HitRecord& want, const HitRecord& got, const Tolerances& tol) {
  if (!want.hit) return;
  forEachFloatField([&](const auto& f) { addFieldErrors(stats, f, want, got, tol); });
}

// Checks each component of the field within its bound (named as hit_fields.h names it) and records its error.
template <typename T>
void checkField(Expectations& expect, ErrorStats& stats, size_t item, const FloatField<T>& f, const HitRecord& want,
                const HitRecord& got, const Tolerances& tol) {
  const T& e = want.*f.member;
  for (size_t k = 0; k < componentsOf(f, want); ++k)
    expect.near(item, componentName(f.name, e, k), component(e, k), component(got.*f.member, k),
                component(tol.*f.tolerance, k));
  addFieldErrors(stats, f, want, got, tol);
}

}  // namespace ser

#include "framework/reference/procedural.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "framework/reference/float_error.h"

namespace ser {

SphereTest testSphere(const ObjectRay& ray, const Aabb& box) {
  const double u = kFloatUnitRoundoff;
  const glm::dvec3 bmin(box.min), bmax(box.max);
  const glm::dvec3 center = (bmin + bmax) * 0.5;
  const glm::dvec3 ext = bmax - bmin;
  const double radius = 0.5 * std::min({ext.x, ext.y, ext.z});
  const glm::dvec3& o = ray.origin;
  const glm::dvec3& d = ray.direction;
  const glm::dvec3 oc = o - center;
  const double a = glm::dot(d, d);
  const double b = glm::dot(oc, d);
  const double c = glm::dot(oc, oc) - radius * radius;

  SphereTest r;
  r.disc = b * b - a * c;

  // Section 4.1: input errors (2-norm bounds from the per-component ones) and each rounding.
  const double rootThree = std::sqrt(3.0);
  const double centerError = u * normInf(center);
  const double ocError = rootThree * (ray.originError + centerError + u * normInf(oc));
  const double dError = rootThree * ray.directionError;
  const double R = glm::length(oc), Dn = glm::length(d);
  const double aError = floatGamma(3) * a + 2.0 * Dn * dError + dError * dError;
  const double bError = floatGamma(3) * R * Dn + R * dError + Dn * ocError + ocError * dError;
  const double cError = floatGamma(4) * (R * R + radius * radius) + 2.0 * R * ocError + ocError * ocError +
                        2.0 * u * radius * radius;
  r.discError = floatGamma(2) * (b * b + a * std::abs(c)) + (2.0 * std::abs(b) + bError) * bError +
                (a + aError) * cError + std::abs(c) * aError;
  r.discSign = r.disc > r.discError ? Sign::Positive : r.disc < -r.discError ? Sign::Negative : Sign::Uncertain;
  if (r.discSign == Sign::Negative) return r;

  const double disc = std::max(r.disc, 0.0);
  const double s = std::sqrt(disc);
  // |sqrt(x') - sqrt(x)| over |x' - x| <= discError, plus the sqrt's own rounding.
  const double sError = std::sqrt(disc + r.discError) - std::sqrt(std::max(disc - r.discError, 0.0)) + u * s;
  const double aLow = a - aError;
  const double rLow = radius * (1.0 - 2.0 * u);
  for (int k = 0; k < 2; ++k) {
    SphereRoot& root = r.roots[k];
    const double num = k == 0 ? -b - s : -b + s;
    root.t = num / a;
    root.hitKind = uint32_t(k);
    const double numError = bError + sError + u * (std::abs(b) + s);
    root.tError = (numError + std::abs(root.t) * aError) / aLow + u * std::abs(root.t);
    double worst = 0;
    for (int i = 0; i < 3; ++i) {
      root.normal[i] = (o[i] + root.t * d[i] - center[i]) / radius;
      // fl(fl(o + t d) - center) / radius: rounding, then the errors of o, t, d, center and radius.
      const double e = floatGamma(3) * (std::abs(o[i]) + std::abs(root.t * d[i]) + std::abs(center[i])) +
                       ray.originError + std::abs(root.t) * ray.directionError +
                       (std::abs(d[i]) + ray.directionError) * root.tError + centerError;
      worst = std::max(worst, e / rLow + std::abs(root.normal[i]) * 3.0 * u);
    }
    root.normalError = worst;
  }
  return r;
}

}  // namespace ser

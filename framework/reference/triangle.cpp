#include "framework/reference/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "framework/reference/float_error.h"

namespace ser {
namespace {

// Section 3.4: the largest intermediate magnitude the model admits: a sum of three terms <= 2^125 stays
// below 2^127 < FLT_MAX, so nothing overflows.
constexpr double kModelMax = 0x1p125;

Sign signBeyond(double x, double bound) {
  if (x > bound) return Sign::Positive;
  if (x < -bound) return Sign::Negative;
  return Sign::Uncertain;
}

}  // namespace

TriangleTest testTriangle(const ObjectRay& ray, const std::array<glm::dvec3, 3>& vtx) {
  TriangleTest r;
  if (vtx[0] == vtx[1] || vtx[1] == vtx[2] || vtx[2] == vtx[0]) {
    // Woop's U, V, W then contain x*y - x*y or cancel pairwise exactly in any float evaluation: det == 0.
    r.degenerate = true;
    return r;
  }
  const glm::dvec3 n = glm::cross(vtx[1] - vtx[0], vtx[2] - vtx[0]);
  if (n == glm::dvec3(0))
    throw std::invalid_argument("triangle with three distinct collinear vertices: repeat a vertex instead");

  const glm::dvec3& o = ray.origin;
  const glm::dvec3& d = ray.direction;
  const std::array<glm::dvec3, 3> rel = {vtx[0] - o, vtx[1] - o, vtx[2] - o};
  r.edge = {glm::dot(d, glm::cross(rel[1], rel[2])), glm::dot(d, glm::cross(rel[2], rel[0])),
            glm::dot(d, glm::cross(rel[0], rel[1]))};
  r.det = glm::dot(d, n);
  r.t = r.det != 0 ? glm::dot(rel[0], n) / r.det : std::numeric_limits<double>::infinity();
  r.u = r.det != 0 ? r.edge[1] / r.det : 0;
  r.v = r.det != 0 ? r.edge[2] / r.det : 0;
  const double sumAbs = std::abs(r.edge[0]) + std::abs(r.edge[1]) + std::abs(r.edge[2]);
  const double absDet = std::abs(r.det);
  const double absT = std::abs(r.t);

  // Section 3: Woop's shear for every axis the implementation may take as the major one (its float
  // direction is within E_d of ours, so near-ties may go either way); the bounds are the worst of them.
  const double dMax = normInf(d);
  double worstT = 0, worstBary = 0, worstDetError = 0;
  bool outsideModel = false;
  r.edgeError = {0, 0, 0};
  bool evaluated = false;
  for (int kz = 0; kz < 3; ++kz) {
    const double dz = std::abs(d[kz]);
    if (dz + ray.directionError < dMax - ray.directionError || dz <= ray.directionError) continue;
    const int kx = (kz + 1) % 3, ky = (kz + 2) % 3;
    const double sx = d[kx] / d[kz], sy = d[ky] / d[kz];
    const double dzLow = dz - ray.directionError;
    evaluated = true;
    // Section 3.4: no intermediate may overflow; outside that range the triangle is outside the model
    // and every outcome is accepted for it. (Underflow is covered by the kFloatMinNormal terms.)
    const auto inModel = [](double x) { return x <= kModelMax; };
    outsideModel |= !inModel(1.0 / dz);
    // Per vertex: the sheared coordinates' magnitude (lat), the rounding error of computing them
    // (gamma_4: a subtraction, the shear factor, a product, a subtraction), and that plus the shift the
    // float object-space ray causes (origin error on two terms, shear-factor error times |A'z|).
    std::array<double, 3> lat{}, eRound{}, eTotal{}, z{};
    for (int i = 0; i < 3; ++i) {
      const glm::dvec3& a = rel[i];
      const double x = a[kx] - sx * a[kz], y = a[ky] - sy * a[kz];
      lat[i] = std::max(std::abs(x), std::abs(y));
      // With flush-to-zero each of the 4 operations may also lose up to 2^-126, the shear factor's
      // multiplied by |A'z| (section 3.4).
      eRound[i] = floatGamma(4) * std::max(std::abs(a[kx]) + std::abs(sx * a[kz]), std::abs(a[ky]) + std::abs(sy * a[kz])) +
                  kFloatMinNormal * (3 + std::abs(a[kz]));
      const double shift = 2.0 * ray.originError + 2.0 * ray.directionError * std::abs(a[kz]) / dzLow;
      eTotal[i] = eRound[i] + shift;
      z[i] = std::abs(a[kz]) / dz;
      outsideModel |= !inModel(std::abs(a[kx]) + std::abs(sx * a[kz])) || !inModel(std::abs(a[ky]) + std::abs(sy * a[kz])) ||
                      !inModel(z[i]);
    }
    // Woop's 2D cross products (two products each), T's terms U_w,i * Sz A'z_i and det in Woop's units.
    for (int p = 0; p < 3; ++p) {
      const int q = (p + 1) % 3;
      outsideModel |= !inModel(lat[p] * lat[q]) || !inModel(lat[p] * lat[q] * (1 + z[(p + 2) % 3]));
    }
    outsideModel |= !inModel(absDet / dz) || (absDet != 0 && !inModel(absT * (1 + z[0] + z[1] + z[2])));
    // A 2x2 cross product P.x Q.y - P.y Q.x of coordinates with errors eP, eQ: the propagated input error
    // plus the rounding of two products and a subtraction. Times dz: Woop's units to the triple products.
    const auto cross2 = [&](int p, int q, const std::array<double, 3>& e) {
      return dz * (2.0 * (lat[p] * e[q] + lat[q] * e[p] + e[p] * e[q]) +
                   2.0 * floatGamma(2) * (lat[p] + e[p]) * (lat[q] + e[q]) + 3 * kFloatMinNormal);
    };
    // U uses vertices 1, 2; V uses 2, 0; W uses 0, 1.
    const std::array<double, 3> edgeTotal = {cross2(1, 2, eTotal), cross2(2, 0, eTotal), cross2(0, 1, eTotal)};
    const std::array<double, 3> edgeRound = {cross2(1, 2, eRound), cross2(2, 0, eRound), cross2(0, 1, eRound)};
    for (int i = 0; i < 3; ++i) r.edgeError[i] = std::max(r.edgeError[i], edgeTotal[i]);
    const double detError = edgeTotal[0] + edgeTotal[1] + edgeTotal[2] + floatGamma(2) * sumAbs + 2 * kFloatMinNormal * dz;
    worstDetError = std::max(worstDetError, detError);
    if (absDet == 0 || detError >= 0.5 * absDet) continue;  // grazing, decided below
    // Section 3.2. t = T / det, T = sum U_i z_i with z_i = Sz A'z_i (gamma_3); the edge functions' rounding
    // error moves t by at most sum dU_i (z_i + |t|) / |det|; T's products and sum add gamma_6.
    const double second = 1.0 / (1.0 - detError / absDet);
    double fromEdges = 0, weighted = 0;
    for (int i = 0; i < 3; ++i) {
      fromEdges += edgeRound[i] * (z[i] + absT);
      weighted += std::abs(r.edge[i]) * z[i];
    }
    // Underflow in T (Sz A'z, three products, two sums: 6 terms of 2^-126 in Woop's units, times dz) and
    // in the quotient.
    const double rounding = (fromEdges + floatGamma(6) * weighted + floatGamma(2) * absT * sumAbs +
                             6 * kFloatMinNormal * dz) / absDet +
                            kFloatUnitRoundoff * absT + kFloatMinNormal;
    // The float ray's own error moves the plane intersection by (dO . n + t dD . n) / (d . n).
    const double perturbation = (ray.originError + absT * ray.directionError) * norm1(n) / absDet;
    worstT = std::max(worstT, second * (rounding + perturbation));
    for (int k = 1; k < 3; ++k) {
      const double b = std::abs(k == 1 ? r.u : r.v);
      worstBary = std::max(worstBary, second * (edgeTotal[k] / absDet + b * (detError / absDet + kFloatUnitRoundoff)));
    }
  }
  if (outsideModel) {
    r.outsideModel = true;
    r.edgeError.fill(std::numeric_limits<double>::infinity());
    worstDetError = std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 3; ++i) r.edgeSign[i] = signBeyond(r.edge[i], r.edgeError[i]);
  // No axis evaluated: the direction's error reaches its size, nothing is knowable.
  r.grazing = !evaluated || absDet == 0 || worstDetError >= 0.5 * absDet;
  if (r.grazing) {
    // The ray is (nearly) in the triangle's plane: the float det may have either sign or vanish.
    r.tError = r.baryError = std::numeric_limits<double>::infinity();
    return r;
  }
  r.tError = worstT;
  r.baryError = worstBary;
  return r;
}

Coverage coverage(const TriangleTest& test) {
  if (test.degenerate) return Coverage::Miss;
  bool pos = false, neg = false, uncertain = false;
  for (Sign s : test.edgeSign) {
    pos |= s == Sign::Positive;
    neg |= s == Sign::Negative;
    uncertain |= s == Sign::Uncertain;
  }
  if (pos && neg) return Coverage::Miss;
  if (uncertain || test.grazing) return Coverage::Maybe;
  return Coverage::Hit;
}

bool exactHit(const TriangleTest& test) {
  if (test.degenerate || test.det == 0) return false;
  const auto& e = test.edge;
  const bool allNonNeg = e[0] >= 0 && e[1] >= 0 && e[2] >= 0;
  const bool allNonPos = e[0] <= 0 && e[1] <= 0 && e[2] <= 0;
  return allNonNeg || allNonPos;
}

}  // namespace ser

#include "framework/reference/triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "framework/reference/float_error.h"

namespace ser {
namespace {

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
  const glm::dvec3 a = vtx[0] - o, b = vtx[1] - o, c = vtx[2] - o;
  r.edge = {glm::dot(d, glm::cross(b, c)), glm::dot(d, glm::cross(c, a)), glm::dot(d, glm::cross(a, b))};
  r.det = glm::dot(d, n);

  // Section 3.1. L bounds every shifted vertex coordinate, D = |d_kz| is Woop's major direction axis.
  const double L = std::max({normInf(a), normInf(b), normInf(c)});
  const double D = normInf(d);
  // eta: how far the float object-space ray moves a sheared vertex coordinate (origin and shear errors).
  const double eta = 2.0 * ray.originError + 2.0 * ray.directionError * L / D;
  // Sheared coordinates are <= 2L with relative error gamma_4; one 2x2 cross gives 8 gamma_10 L^2, the ray's
  // own error 8 L eta; the factor D converts Woop's units into the triple products used here.
  r.edgeError = D * (8.0 * floatGamma(10) * L * L + 8.0 * L * eta);
  for (int i = 0; i < 3; ++i) r.edgeSign[i] = signBeyond(r.edge[i], r.edgeError);

  const double sumAbs = std::abs(r.edge[0]) + std::abs(r.edge[1]) + std::abs(r.edge[2]);
  const double detError = 3.0 * r.edgeError + floatGamma(2) * sumAbs;
  r.grazing = std::abs(r.det) <= 4.0 * r.edgeError || detError >= 0.5 * std::abs(r.det);
  if (r.grazing) {
    // The ray is (nearly) in the triangle's plane: the float det may have either sign or vanish.
    const double inf = std::numeric_limits<double>::infinity();
    r.t = r.det != 0 ? glm::dot(a, n) / r.det : inf;
    r.tError = inf;
    r.baryError = inf;
    r.u = r.det != 0 ? r.edge[1] / r.det : 0;
    r.v = r.det != 0 ? r.edge[2] / r.det : 0;
    return r;
  }

  r.t = glm::dot(a, n) / r.det;
  r.u = r.edge[1] / r.det;
  r.v = r.edge[2] / r.det;
  const double absDet = std::abs(r.det);
  const double absT = std::abs(r.t);
  // Section 3.2: 1/(1 - detError/|det|) makes the first-order bounds rigorous (it is <= 2 here).
  const double second = 1.0 / (1.0 - detError / absDet);
  const double rounding = floatGamma(4) * (L / D) * sumAbs / absDet + floatGamma(3) * absT +
                          (L / D + absT) * 24.0 * floatGamma(10) * L * L * D / absDet;
  const double perturbation = (ray.originError + absT * ray.directionError) * norm1(n) / absDet;
  r.tError = second * (rounding + perturbation);
  const double maxBary = std::max(std::abs(r.u), std::abs(r.v));
  r.baryError = second * (r.edgeError / absDet + maxBary * (detError / absDet + kFloatUnitRoundoff));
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

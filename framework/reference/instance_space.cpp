#include "framework/reference/instance_space.h"

#include "framework/reference/float_error.h"

namespace ser {

ObjectRay objectRayFor(const Transform& transform, const Ray& ray) {
  ObjectRay r;
  r.objectToWorld = affineOf(transform);
  r.worldToObject = inverseOf(r.objectToWorld);
  const glm::dvec3 o(ray.origin), d(ray.direction);
  r.origin = applyPoint(r.worldToObject, o);
  r.direction = applyVector(r.worldToObject, d);

  const double normA = normInf(r.objectToWorld.linear);
  const double normW = normInf(r.worldToObject.linear);
  r.conditionNumber = normA * normW;
  // Any backward-stable 3x3 inversion (GEPP: c_n = 2n, growth <= 2^(n-1) = 4; adjugate: 2x2 cofactors, a
  // 3-term determinant and a division) has ||dW|| <= c u kappa ||W|| with c <= 3 n^2 = 27 (section 2.1).
  r.inverseError = floatGamma(27) * r.conditionNumber;
  // o_obj = W (o - t) or W o + (-W t): gamma_4 for the arithmetic plus e_inv for the inverse (section 2.2).
  r.originError = (floatGamma(4) + r.inverseError) * normW * (normInf(o) + normInf(r.objectToWorld.translation));
  // d_obj = W d: a 3-term dot product per component.
  r.directionError = (floatGamma(3) + r.inverseError) * normW * normInf(d);
  // Underflow (section 2.4): with flush-to-zero each operation may also lose an absolute amount below the
  // smallest normal float: 6 operations per origin component (a subtraction, 3 products, 2 additions), 5
  // per direction component; the extra 2 and 1 cover their growth through the later roundings.
  r.originError += 8 * kFloatMinNormal;
  r.directionError += 6 * kFloatMinNormal;
  return r;
}

glm::dmat4x3 objectToWorldError(const ObjectRay& r) {
  // An implementation may hand back the stored matrix (error 0) or re-invert a stored float inverse; the
  // latter's first-order error is A dW A, bounded by e_inv (1 + kappa) ||A|| (section 2.3).
  const double normA = normInf(r.objectToWorld.linear);
  const double linear = r.inverseError * (1.0 + r.conditionNumber) * normA;
  // t = -A w with both A and w = -W t recomputed: the errors of A (above) and of w (worldToObjectError)
  // propagate, and ||A|| ||W|| = kappa.
  const double translation =
      (floatGamma(3) + r.inverseError * (1.0 + r.conditionNumber)) * normA * normInf(r.worldToObject.translation) +
      (floatGamma(3) + r.inverseError) * r.conditionNumber * normInf(r.objectToWorld.translation);
  glm::dmat4x3 e;
  for (int col = 0; col < 3; ++col) e[col] = glm::dvec3(linear);
  e[3] = glm::dvec3(translation);
  return e;
}

glm::dmat4x3 worldToObjectError(const ObjectRay& r) {
  const double normW = normInf(r.worldToObject.linear);
  const double linear = r.inverseError * normW;
  const double translation =
      (floatGamma(3) + r.inverseError) * normW * normInf(r.objectToWorld.translation);
  glm::dmat4x3 e;
  for (int col = 0; col < 3; ++col) e[col] = glm::dvec3(linear);
  e[3] = glm::dvec3(translation);
  return e;
}

}  // namespace ser

#include "framework/reference/matrix.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace ser {

Affine affineOf(const Transform& t) {
  Affine a;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) a.linear[col][row] = double(t.m[row][col]);
    a.translation[row] = double(t.m[row][3]);
  }
  return a;
}

Affine inverseOf(const Affine& a) {
  const glm::dmat3& m = a.linear;
  // det = c0 . (c1 x c2) with columns c_i; the inverse's rows are the cross products of column pairs / det.
  const glm::dvec3 r0 = glm::cross(m[1], m[2]);
  const glm::dvec3 r1 = glm::cross(m[2], m[0]);
  const glm::dvec3 r2 = glm::cross(m[0], m[1]);
  const double det = glm::dot(m[0], r0);
  if (det == 0.0 || !std::isfinite(det))
    throw std::invalid_argument("instance transform is singular: Vulkan requires it to be invertible");
  Affine inv;
  for (int col = 0; col < 3; ++col) {
    inv.linear[col][0] = r0[col] / det;
    inv.linear[col][1] = r1[col] / det;
    inv.linear[col][2] = r2[col] / det;
  }
  inv.translation = -(inv.linear * a.translation);
  return inv;
}

glm::dvec3 applyPoint(const Affine& a, glm::dvec3 p) { return a.linear * p + a.translation; }
glm::dvec3 applyVector(const Affine& a, glm::dvec3 v) { return a.linear * v; }

glm::dmat4x3 mat4x3Of(const Affine& a) {
  glm::dmat4x3 r;
  for (int col = 0; col < 3; ++col) r[col] = a.linear[col];
  r[3] = a.translation;
  return r;
}

double normInf(glm::dvec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

double normInf(const glm::dmat3& m) {
  double best = 0;
  for (int row = 0; row < 3; ++row)
    best = std::max(best, std::abs(m[0][row]) + std::abs(m[1][row]) + std::abs(m[2][row]));
  return best;
}

double norm1(glm::dvec3 v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }

}  // namespace ser

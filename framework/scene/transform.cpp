// Transform constructors and composition (scene.h), and Geometry::primitiveCount.
//
// Every product is formed in double and rounded to float once per entry, so a composed transform differs
// from the exact product by at most one float rounding per entry. The reference model never relies on
// that: it reads back whatever floats ended up in Transform::m, exactly as the GPU does.
#include "framework/scene/scene.h"

#include <cmath>
#include <numbers>

namespace ser {

Transform Transform::translation(glm::vec3 t) {
  Transform r;
  r.m[0][3] = t.x;
  r.m[1][3] = t.y;
  r.m[2][3] = t.z;
  return r;
}

Transform Transform::scale(glm::vec3 s) {
  Transform r;
  r.m[0][0] = s.x;
  r.m[1][1] = s.y;
  r.m[2][2] = s.z;
  return r;
}

Transform Transform::rotation(glm::vec3 axis, float degrees) {
  // Rodrigues' formula R = c I + s [a]x + (1 - c) a a^T, right-handed (counter-clockwise looking down the
  // axis towards the origin). The axis is renormalized in double so a float-rounded unit axis is harmless.
  const double ax = axis.x, ay = axis.y, az = axis.z;
  const double len = std::sqrt(ax * ax + ay * ay + az * az);
  const double x = ax / len, y = ay / len, z = az / len;
  const double rad = double(degrees) * std::numbers::pi / 180.0;
  const double c = std::cos(rad), s = std::sin(rad), k = 1.0 - c;
  const double rot[3][3] = {
      {c + x * x * k, x * y * k - z * s, x * z * k + y * s},
      {y * x * k + z * s, c + y * y * k, y * z * k - x * s},
      {z * x * k - y * s, z * y * k + x * s, c + z * z * k},
  };
  Transform r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = float(rot[i][j]);
  return r;
}

Transform Transform::then(const Transform& outer) const {
  // outer * this on homogeneous 4x4 matrices whose last row is (0, 0, 0, 1).
  Transform r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      double sum = j == 3 ? double(outer.m[i][3]) : 0.0;
      for (int k = 0; k < 3; ++k) sum += double(outer.m[i][k]) * double(m[k][j]);
      r.m[i][j] = float(sum);
    }
  }
  return r;
}

uint32_t Geometry::primitiveCount() const {
  if (isTriangles()) return uint32_t(triangles().indices.size() / 3);
  return uint32_t(aabbs().boxes.size());
}

}  // namespace ser

// Ray-triangle intersection in object space, in double, with the error bounds of a float32 watertight
// implementation (Woop, Benthin, Wald 2013, "Watertight Ray/Triangle Intersection"; ERROR_ANALYSIS.md s. 3).
//
// With a = v0 - o, b = v1 - o, c = v2 - o (object space) the three edge functions are the triple products
//   U = d . (b x c)  (weight of v0, sign of the side of edge v1->v2)
//   V = d . (c x a)  (weight of v1, edge v2->v0)
//   W = d . (a x b)  (weight of v2, edge v0->v1)
// and det = U + V + W = d . n with n = (v1 - v0) x (v2 - v0). They are Woop's sheared 2D edge functions
// times -d_kz (the shear has determinant 1), so their signs decide the same hit. The ray hits when U, V, W
// share a sign; then t = (a . n) / det and the barycentrics (Vulkan's b, c: weights of v1, v2,
// primsrast-polygon-barycentrics) are u = V / det, v = W / det.
//
// Facing (Ray Face Culling, "Determination"): the spec computes the triangle's area in ray space, where the
// ray runs along -z; "if a is negative then the intersection is with the front face". That area is
// -1/2 * the z component of n expressed in ray space, i.e. a = (d . n) / (2 |d|) after the proper rotation
// into ray space, so FRONT-FACING <=> det = d . n < 0: seen from the ray origin in a right-handed system the
// vertices run counter-clockwise (the spec's note: clockwise in a left-handed system). It is evaluated in
// acceleration-structure space of the BLAS, i.e. with the object-space ray, so a mirroring instance
// transform (negative determinant) does NOT change the facing although the triangle's world-space winding
// as seen from the ray is reversed. a == 0 is never a hit ("unconditionally culled").
#pragma once

#include <array>

#include <glm/vec3.hpp>

#include "framework/reference/instance_space.h"

namespace ser {

// The sign of a quantity once the float error bound is taken into account.
enum class Sign { Negative, Positive, Uncertain };

struct TriangleTest {
  bool degenerate = false;             // a repeated vertex: zero area, never a candidate
  std::array<double, 3> edge{};        // U, V, W
  std::array<double, 3> edgeError{};   // bound on each one's float error (same units)
  std::array<Sign, 3> edgeSign{};      // sign of U, V, W beyond edgeError
  double det = 0;                      // d . n
  bool grazing = false;                // det's error reaches |det| / 2: t, barycentrics, facing unknowable
  bool outsideModel = false;           // an intermediate would underflow or overflow in float32 (also grazing)
  double t = 0, tError = 0;
  double u = 0, v = 0, baryError = 0;  // barycentric error bound, same for u and v
};

// Throws std::invalid_argument for three distinct collinear vertices: the exact area is 0 but a float
// implementation may compute a nonzero one, so such a triangle has no well-defined expected outcome
// (degenerate triangles in scenes must repeat a vertex, which every float evaluation also sees as a == 0).
TriangleTest testTriangle(const ObjectRay& ray, const std::array<glm::dvec3, 3>& vertices);

enum class Coverage { Hit, Miss, Maybe };

// Hit: all three edge signs certain and equal. Miss: two certain signs differ (no float evaluation can make
// them agree). Maybe: the ray is within the error bound of an edge or vertex.
Coverage coverage(const TriangleTest& test);

// The exact-arithmetic verdict, for the primary outcome: all edge functions of one sign (zero allowed,
// Vulkan's tie-breaking on edges is implementation-defined) and det != 0.
bool exactHit(const TriangleTest& test);

}  // namespace ser

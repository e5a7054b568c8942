// The suite's procedural intersection programs, defined here and implemented exactly by the shaders
// (shaders/intersection_*.rint); the reference evaluates the same formulas in double.
//
// IntersectionProgram::Sphere, for the AABB `box` of the candidate primitive, all in object space:
//   o = gl_ObjectRayOriginEXT, d = gl_ObjectRayDirectionEXT          (float, see instance_space.h)
//   center = (box.min + box.max) * 0.5                                (1 rounding, *0.5 exact)
//   radius = 0.5 * min(box.max.x - box.min.x, .y, .z)                 (1 rounding per difference)
//   oc = o - center
//   a = dot(d, d); b = dot(oc, d); c = dot(oc, oc) - radius * radius
//   disc = b * b - a * c;  if (disc < 0) report nothing
//   s = sqrt(disc); t0 = (-b - s) / a; t1 = (-b + s) / a
//   if (gl_RayTminEXT <= t0 && t0 <= gl_RayTmaxEXT)      reportIntersectionEXT(t0, 0)
//   else if (gl_RayTminEXT <= t1 && t1 <= gl_RayTmaxEXT) reportIntersectionEXT(t1, 1)
//   hit attribute vec3 = (o + t * d - center) / radius  (object-space unit normal, attributeCount 3),
//   written before the report, for the t being reported.
// At most ONE report per invocation. gl_RayTmaxEXT is the current closest t; since t0 <= t1 a t0 beyond it
// puts t1 beyond it too, so the root chosen is the same as with the ray's own tMax, and a report beyond
// the current closest is rejected by OpReportIntersectionKHR anyway. The sphere lies inside the box, so the
// shader runs whenever its hit is in [tMin, tMax]; extra invocations (the spec lets AABB bounds grow, and
// the shader may run more than once per candidate) report the same thing.
#pragma once

#include <array>

#include "framework/reference/instance_space.h"
#include "framework/reference/triangle.h"
#include "framework/scene/scene.h"

namespace ser {

struct SphereRoot {
  double t = 0, tError = 0;
  std::array<double, 3> normal{};  // the attributes
  double normalError = 0;          // per component
  uint32_t hitKind = 0;            // 0 for t0, 1 for t1
};

struct SphereTest {
  double disc = 0, discError = 0;
  Sign discSign = Sign::Negative;  // Positive: two roots for sure; Uncertain: grazing the sphere
  std::array<SphereRoot, 2> roots;  // meaningful unless discSign == Negative (disc clamped to 0 if < 0)
};

// Section 4 of ERROR_ANALYSIS.md.
SphereTest testSphere(const ObjectRay& ray, const Aabb& box);

}  // namespace ser

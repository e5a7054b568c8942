// What the reference model says a ray produces: every value a hit-object getter or a closest-hit/miss
// built-in can return, in double precision, plus the set of outcomes that are all acceptable when the ray
// is too close to a decision boundary for float hardware to be held to one answer.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x3.hpp>
#include <glm/vec3.hpp>

namespace ser {

inline constexpr uint32_t kHitKindFrontFacingTriangle = 0xFE;  // gl_HitKindFrontFacingTriangleEXT
inline constexpr uint32_t kHitKindBackFacingTriangle = 0xFF;   // gl_HitKindBackFacingTriangleEXT

struct HitRecord {
  bool hit = false;

  // Miss only.
  uint32_t missIndex = 0;  // (ray.missIndex & 0xFFFF)

  // Hit only: undefined for a miss, never compare them there.
  double t = 0;                   // gl_HitTEXT, in the ray's parametric space (direction not normalized)
  uint32_t instanceIndex = 0;     // gl_InstanceID: index of the instance in the TLAS
  uint32_t instanceCustomIndex = 0;
  uint32_t geometryIndex = 0;
  uint32_t primitiveIndex = 0;
  uint32_t hitKind = 0;           // 0xFE/0xFF for triangles; the intersection program's kind for AABBs
  uint32_t sbtRecordIndex = 0;    // hit group record index, see Scene::hitGroups
  bool triangle = true;
  glm::dvec3 objectOrigin{0};     // gl_ObjectRayOriginEXT
  glm::dvec3 objectDirection{0};  // gl_ObjectRayDirectionEXT
  glm::dmat4x3 objectToWorld{1};  // gl_ObjectToWorldEXT (4 columns of 3)
  glm::dmat4x3 worldToObject{1};  // gl_WorldToObjectEXT
  // Triangles: barycentrics (u, v) of vertices 1 and 2. Sphere program: object-space unit normal (x, y, z).
  std::array<double, 4> attributes{};
  uint32_t attributeCount = 0;
};

// All outcomes the specification and float precision allow for one ray. Usually one; more when the ray
// passes within the error bound of an edge, a vertex, tMin/tMax, or two candidates at nearly equal t, or
// when traversal order decides (terminate-on-first-hit, terminating any-hit).
struct RayOutcome {
  std::vector<HitRecord> acceptable;
  std::string ambiguity;  // why there is more than one outcome; empty when there is exactly one
  // Outcomes the specification allows only because watertightness is a "should" (raytraversal.adoc,
  // Watertightness: implementations "should not double-hit or miss when a ray intersects a shared edge"):
  // a ray through a shared edge of two equally facing triangles missing both. Not in `acceptable`; a
  // driver returning one of them is conformant but earns a QualityWarning.
  std::vector<HitRecord> watertightnessViolations;

  bool ambiguous() const { return acceptable.size() > 1; }
};

}  // namespace ser

#include "framework/reference/flags.h"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ser {

void validateRay(const Ray& ray) {
  const auto finite3 = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite3(ray.origin) || !finite3(ray.direction))
    throw std::invalid_argument("ray origin and direction must be finite");
  // VUID-RuntimeSpirv-OpTraceRayKHR-06356 (non-negative), -06358 (not NaN), -06357 (tMin <= tMax): +inf
  // is valid for both, and a ray with tMin = +inf can hit nothing.
  if (!(ray.tMin >= 0) || !(ray.tMax >= 0))
    throw std::invalid_argument("ray tMin and tMax must be non-negative and not NaN");
  if (ray.tMin > ray.tMax) throw std::invalid_argument("ray tMin must not exceed tMax");
  if (ray.direction == glm::vec3(0)) throw std::invalid_argument("ray direction must not be zero");
  const uint32_t f = ray.flags;
  const auto count = [f](uint32_t mask) { return std::popcount(f & mask); };
  if (count(kRayOpaque | kRayNoOpaque | kRayCullOpaque | kRayCullNoOpaque) > 1)
    throw std::invalid_argument("ray flags: Opaque, NoOpaque, CullOpaque and CullNoOpaque are mutually exclusive");
  if (count(kRayCullBackFacingTriangles | kRayCullFrontFacingTriangles) > 1)
    throw std::invalid_argument("ray flags: CullBackFacing and CullFrontFacing are mutually exclusive");
  if (count(kRaySkipTriangles | kRaySkipAabbs) > 1)
    throw std::invalid_argument("ray flags: SkipTriangles and SkipAABBs are mutually exclusive");
  if ((f & kRaySkipTriangles) && (f & (kRayCullBackFacingTriangles | kRayCullFrontFacingTriangles)))
    throw std::invalid_argument("ray flags: SkipTriangles excludes the facing-cull flags");
}

bool instanceVisible(const Instance& instance, const Ray& ray) {
  return (instance.mask & ray.cullMask & 0xFFu) != 0;
}

bool skippedByPrimitiveType(bool triangles, uint32_t rayFlags) {
  return triangles ? (rayFlags & kRaySkipTriangles) != 0 : (rayFlags & kRaySkipAabbs) != 0;
}

bool frontFacing(bool detNegative, const Instance& instance) {
  return detNegative != ((instance.flags & kInstanceFlipFacing) != 0);
}

bool culledByFacing(bool front, const Instance& instance, uint32_t rayFlags) {
  if (instance.flags & kInstanceCullDisable) return false;
  if (front) return (rayFlags & kRayCullFrontFacingTriangles) != 0;
  return (rayFlags & kRayCullBackFacingTriangles) != 0;
}

bool effectiveOpaque(const Geometry& geometry, const Instance& instance, uint32_t rayFlags) {
  if ((instance.flags & kInstanceForceOpaque) && (instance.flags & kInstanceForceNoOpaque))
    throw std::invalid_argument(
        "instance flags: FORCE_OPAQUE and FORCE_NO_OPAQUE together are contradictory "
        "(Ray Opacity Culling gives neither precedence); the reference refuses to guess");
  bool opaque = geometry.opaque;
  if (instance.flags & kInstanceForceOpaque) opaque = true;
  if (instance.flags & kInstanceForceNoOpaque) opaque = false;
  if (rayFlags & kRayOpaque) opaque = true;
  if (rayFlags & kRayNoOpaque) opaque = false;
  return opaque;
}

bool culledByOpacity(bool opaque, uint32_t rayFlags) {
  return opaque ? (rayFlags & kRayCullOpaque) != 0 : (rayFlags & kRayCullNoOpaque) != 0;
}

Verdict confirm(bool opaque, AnyHit anyHit) {
  if (opaque) return Verdict::Accepted;
  switch (anyHit) {
    case AnyHit::None:
    case AnyHit::Accept: return Verdict::Accepted;
    case AnyHit::Ignore: return Verdict::Dropped;
    case AnyHit::Terminate: return Verdict::Terminates;
  }
  return Verdict::Accepted;
}

uint32_t sbtRecordIndex(const Scene& scene, const Instance& instance, const Ray& ray, uint32_t geometryIndex) {
  const uint64_t index = uint64_t(instance.sbtOffset & 0xFFFFFFu) + (ray.sbtOffset & 0xFu) +
                         uint64_t(ray.sbtStride & 0xFu) * geometryIndex;
  if (index >= scene.hitGroups.size())
    throw std::out_of_range("hit group record index " + std::to_string(index) + " is outside the " +
                            std::to_string(scene.hitGroups.size()) + " hit groups of scene '" + scene.name + "'");
  return uint32_t(index);
}

}  // namespace ser

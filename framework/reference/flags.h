// The culling, opacity and any-hit rules of Vulkan's Ray Traversal chapter (chapters/raytraversal.adoc),
// one small function per rule, applied by trace.cpp to each intersection candidate.
#pragma once

#include <cstdint>

#include "framework/scene/scene.h"

namespace ser {

// Throws std::invalid_argument for a ray whose traceRayEXT would be undefined: non-finite or negative
// tMin/tMax, tMin > tMax, non-finite origin/direction, or mutually exclusive flags ("Ray Primitive
// Culling": SkipTriangles/SkipAABBs exclusive, SkipTriangles excludes the facing-cull flags; "Ray Face
// Culling": the two facing-cull flags exclusive; "Ray Opacity Culling": Opaque, NoOpaque, CullOpaque,
// CullNoOpaque exclusive; the RuntimeSpirv OpTraceRayKHR VUIDs repeat these).
void validateRay(const Ray& ray);

// Ray Mask Culling: the instance is invisible when (mask & Cull Mask) == 0; only the low 8 bits of each count
// (VkAccelerationStructureInstanceKHR::mask is 8 bits; the SPIR-V Cull Mask's upper bits are ignored).
bool instanceVisible(const Instance& instance, const Ray& ray);

// Ray Primitive Culling: SkipTriangles drops triangle candidates, SkipAABBs drops AABB candidates.
bool skippedByPrimitiveType(bool triangles, uint32_t rayFlags);

// Ray Face Culling. det = d . n in object space (triangle.h); FLIP_FACING reverses the determination.
bool frontFacing(bool detNegative, const Instance& instance);
// CullBackFacing/CullFrontFacing drop by facing, unless the instance has TRIANGLE_FACING_CULL_DISABLE.
bool culledByFacing(bool front, const Instance& instance, uint32_t rayFlags);

// Ray Opacity Culling, "Determination": the geometry's OPAQUE bit, overridden by the instance's
// FORCE_OPAQUE / FORCE_NO_OPAQUE, overridden in turn by the ray's Opaque / NoOpaque. AABB-generated
// candidates start from their AABB geometry's opacity the same way.
bool effectiveOpaque(const Geometry& geometry, const Instance& instance, uint32_t rayFlags);
// "Culling": CullOpaque drops opaque candidates, CullNoOpaque drops non-opaque ones.
bool culledByOpacity(bool opaque, uint32_t rayFlags);

// What Ray Intersection Confirmation does with a candidate that survived culling.
enum class Verdict {
  Dropped,     // culled, or the any-hit shader called ignoreIntersectionEXT
  Accepted,    // opaque (confirmed immediately), no any-hit shader, or an any-hit that returns
  Terminates,  // the any-hit shader called terminateRayEXT: confirmed, and traversal ends
};
// Opaque candidates skip the any-hit shader ("If the intersection is opaque, the candidate is immediately
// confirmed"); non-opaque ones run the hit group's.
Verdict confirm(bool opaque, AnyHit anyHit);

// Shader Binding Table hit-group indexing (Vulkan "Hit Shaders" indexing rule):
//   instanceShaderBindingTableRecordOffset + (sbtRecordOffset & 0xF) + (sbtRecordStride & 0xF) * geometryIndex
// the instance offset being 24 bits. Throws std::out_of_range when the index is outside scene.hitGroups.
uint32_t sbtRecordIndex(const Scene& scene, const Instance& instance, const Ray& ray, uint32_t geometryIndex);

// gl_InstanceCustomIndexEXT is the 24-bit instanceCustomIndex.
inline uint32_t customIndexOf(const Instance& instance) { return instance.customIndex & 0xFFFFFFu; }
// Only the low 16 bits of Miss Index select the miss record.
inline uint32_t missIndexOf(const Ray& ray) { return ray.missIndex & 0xFFFFu; }

}  // namespace ser

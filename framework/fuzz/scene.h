// The fuzz scene: the library's mixed_triangles_aabbs (a triangle quad, spheres in AABBs of three instances,
// one BLAS of two geometries) with what a generated trace varies made reachable: instance masks 0x01, 0x02,
// 0x04, 0x88 (cull masks select them), SBT record offsets 0 (the quad), 4 and 8 (the spheres) so that every
// ray SBT offset and stride 0..3 names a record of the hit's own kind (0..3 triangle groups, 4..15 sphere
// groups, two of each with an accepting any-hit), and 4 miss records. Set-index xors 1..3 stay inside a kind.
#pragma once

#include <optional>

#include "framework/fuzz/program.h"
#include "framework/reference/hit_record.h"
#include "framework/scene/scene.h"

namespace ser::fuzz {

const Scene& fuzzScene();
inline constexpr uint32_t kFuzzMissRecords = 4;

// A ray for one trace: its arguments drawn from rng (those in `fixed`, LiteralArg bits, taken from `like`),
// its geometry redrawn until the reference model gives one outcome that survives moving the origin, the
// direction and the t bounds by a margin (so float error cannot change it). Nothing after 64 tries.
// aim: the ray's origin straight above or below that world point (tilted a little), not anywhere over the scene.
std::optional<Ray> pickRay(Rng& rng, uint32_t fixed, const Ray& like, bool determinate, bool skips,
                           const glm::vec3* aim = nullptr);
// A point of the quad (instance 1, both triangles) in world space, drawn from rng: where record-hit and
// record-from-query aim when a ray over the whole scene found no hit.
glm::vec3 quadPoint(Rng& rng);
// A trace's arguments but its geometry: valid flags (SkipTriangles and SkipAABBs only when `skips`), cull mask,
// SBT offset and stride (bits above the low 4 too), miss index (bits above the low 16 too).
Ray drawArguments(Rng& rng, bool skips);
// The reference's one outcome of a ray pickRay gave.
HitRecord referenceOutcome(const Ray& ray);

}  // namespace ser::fuzz

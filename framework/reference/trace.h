// The CPU reference model: what a conformant Vulkan implementation returns for one ray of a scene,
// computed in double precision by brute force over every instance, geometry and primitive.
//
// Contract: RayOutcome::acceptable[0] is the exact-arithmetic closest hit (or the miss); the list holds
// every outcome the specification allows once float32 error (ERROR_ANALYSIS.md) and the unspecified
// traversal order are accounted for, and nothing else. Each HitRecord fills every field of hit_record.h.
// Compare a GPU result against an entry with the bounds of tolerancesFor (tolerance.h).
//
// Throws std::invalid_argument for an invalid ray or scene (singular transform, collinear distinct
// triangle vertices, contradictory instance flags), std::out_of_range for a hit-group index outside
// Scene::hitGroups, std::runtime_error when a ray sits on too many decision boundaries to enumerate.
#pragma once

#include "framework/reference/hit_record.h"
#include "framework/scene/scene.h"

namespace ser {

RayOutcome traceReference(const Scene& scene, const Ray& ray);

}  // namespace ser

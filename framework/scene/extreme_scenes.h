// Scenes at the numerical edges (issue 7): extreme magnitudes and direction lengths, t-interval
// boundaries, closed meshes probed at shared edges and vertices, rays grazing a triangle's plane,
// zero-area triangles and extreme instance values. Each is a scene.<name> case (cases/scenes.cpp) like
// the rest of the library, tagged Scene::extreme; the name says which kind: extreme_*, watertight_*,
// grazing_*, degenerate_*.
//
// Every ray is valid by the specification (VUID-RuntimeSpirv-OpTraceRayKHR-06355: origin and direction
// finite; -06356: tMin and tMax non-negative; -06357: tMin <= tMax; -06358: no NaN). tMax = +infinity
// satisfies all four and is traced; NaN, infinite origins or directions, negative tMin and tMin > tMax
// are not (they are not tests of an implementation but undefined behaviour).
#pragma once

#include <vector>

#include "framework/scene/scene.h"

namespace ser {

// In library order; each scene keeps to a few hundred rays.
std::vector<Scene> extremeScenes();

}  // namespace ser

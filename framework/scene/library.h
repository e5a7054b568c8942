// The suite's validated scenes: each is traced on the GPU by its scene.<name> case and compared record by
// record with the reference model, and then reused by the hit-object families. Each scene says in its
// comment what it exercises; its rays are chosen to cover that, including rays placed on purpose on
// edges, vertices and tMin/tMax boundaries (where the reference lists every acceptable outcome).
#pragma once

#include <string>
#include <vector>

#include "framework/scene/scene.h"

namespace ser {

const std::vector<Scene>& sceneLibrary();
// Throws std::out_of_range naming the scene when there is none.
const Scene& sceneNamed(const std::string& name);

}  // namespace ser

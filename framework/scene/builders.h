// Small builders the scene library files (library.cpp, extreme_scenes.cpp) share.
#pragma once

#include <utility>
#include <vector>

#include "framework/scene/scene.h"

namespace ser {

inline Geometry triangles(std::vector<glm::vec3> vertices, std::vector<uint32_t> indices, bool opaque = true) {
  return Geometry{Triangles{std::move(vertices), std::move(indices)}, opaque};
}

// A ray from `origin` along `direction` over [tMin, tMax], every other argument at its default (no flags,
// cull mask 0xFF, SBT offset 0, stride 1, miss index 0).
inline Ray makeRay(glm::vec3 origin, glm::vec3 direction, float tMin, float tMax) {
  Ray r;
  r.origin = origin;
  r.direction = direction;
  r.tMin = tMin;
  r.tMax = tMax;
  return r;
}

}  // namespace ser

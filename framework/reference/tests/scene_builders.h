// Small scene builders shared by the reference model's unit tests.
#pragma once

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "framework/reference/trace.h"
#include "framework/scene/scene.h"

namespace ser::test {

// The unit right triangle (0,0,z) (1,0,z) (0,1,z): counter-clockwise seen from +z, normal +z.
inline Geometry rightTriangle(float z = 0, bool opaque = true) {
  Triangles t;
  t.vertices = {{0, 0, z}, {1, 0, z}, {0, 1, z}};
  t.indices = {0, 1, 2};
  return Geometry{t, opaque};
}

inline Geometry sphereBoxes(std::vector<Aabb> boxes, bool opaque = true) { return Geometry{Aabbs{boxes}, opaque}; }

// One instance of one BLAS holding `geometries`, one hit group per geometry (stride 1).
inline Scene sceneOf(std::vector<Geometry> geometries, HitGroup group = {}, Instance instance = {}) {
  Scene s;
  s.name = "unit";
  s.blases.push_back(Blas{geometries});
  s.instances.push_back(instance);
  s.hitGroups.assign(geometries.size(), group);
  return s;
}

inline Ray downRay(float x, float y, float z = 2) {
  Ray r;
  r.origin = {x, y, z};
  r.direction = {0, 0, -1};
  return r;
}

// The single outcome of an unambiguous ray.
inline HitRecord only(const Scene& scene, const Ray& ray) {
  const RayOutcome o = traceReference(scene, ray);
  EXPECT_EQ(o.acceptable.size(), 1u) << o.ambiguity;
  EXPECT_TRUE(o.ambiguity.empty());
  return o.acceptable.at(0);
}

inline bool contains(const RayOutcome& o, auto predicate) {
  return std::any_of(o.acceptable.begin(), o.acceptable.end(), predicate);
}
inline bool hasMiss(const RayOutcome& o) {
  return contains(o, [](const HitRecord& r) { return !r.hit; });
}
inline bool hasT(const RayOutcome& o, double t) {
  return contains(o, [t](const HitRecord& r) { return r.hit && std::abs(r.t - t) < 1e-9; });
}

}  // namespace ser::test

#include "framework/scene/library.h"

#include "framework/scene/builders.h"
#include "framework/scene/extreme_scenes.h"

#include <cmath>
#include <stdexcept>

#include <glm/vec2.hpp>

namespace ser {

namespace {

// The unit right triangle (0,0,z) (1,0,z) (0,1,z).
Geometry rightTriangle(float z, bool opaque = true) { return triangles({{0, 0, z}, {1, 0, z}, {0, 1, z}}, {0, 1, 2}, opaque); }

// The unit quad [0,1]^2 at height z, as two triangles sharing the diagonal (1,0)-(0,1).
Geometry quad(float z, bool opaque = true) {
  return triangles({{0, 0, z}, {1, 0, z}, {0, 1, z}, {1, 1, z}}, {0, 1, 2, 2, 1, 3}, opaque);
}

// The core scenes' rays stop at t = 1000 unless they say otherwise.
Ray ray(glm::vec3 origin, glm::vec3 direction, float tMin = 0.0f, float tMax = 1000.0f) {
  return makeRay(origin, direction, tMin, tMax);
}

// An n x n grid of rays going down (-z) from height `z` over [lo, hi]^2 (cell centres).
std::vector<Ray> downGrid(int n, float lo, float hi, float z = 5.0f) {
  std::vector<Ray> rays;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = lo + (hi - lo) * (i + 0.5f) / n, y = lo + (hi - lo) * (j + 0.5f) / n;
      rays.push_back(ray({x, y, z}, {0, 0, -1}));
    }
  return rays;
}

void append(std::vector<Ray>& to, const std::vector<Ray>& more) { to.insert(to.end(), more.begin(), more.end()); }

std::vector<Ray> withFlags(std::vector<Ray> rays, uint32_t flags) {
  for (Ray& r : rays) r.flags = flags;
  return rays;
}

// One triangle, seen from the front, rays on a grid around it; plus rays exactly through its three
// vertices and along its edges (ambiguous: hit or miss both acceptable).
Scene singleTriangle() {
  Scene s;
  s.name = "single_triangle";
  s.smoke = true;
  s.blases.push_back({{rightTriangle(0)}});
  s.instances.push_back({});
  s.hitGroups.push_back({});
  s.rays = downGrid(8, -0.25f, 1.25f);
  for (glm::vec3 p : {glm::vec3{0, 0, 5}, glm::vec3{1, 0, 5}, glm::vec3{0, 1, 5}, glm::vec3{0.5f, 0, 5},
                      glm::vec3{0, 0.5f, 5}, glm::vec3{0.5f, 0.5f, 5}})
    s.rays.push_back(ray(p, {0, 0, -1}));
  return s;
}

// Two triangles sharing the diagonal edge: rays on the edge must hit one of the two (watertightness),
// rays elsewhere exactly one.
Scene quadSharedEdge() {
  Scene s;
  s.name = "quad_shared_edge";
  s.blases.push_back({{quad(0)}});
  s.instances.push_back({});
  s.hitGroups.push_back({});
  s.rays = downGrid(8, -0.1f, 1.1f);
  for (float t : {0.125f, 0.25f, 0.5f, 0.75f, 0.875f}) s.rays.push_back(ray({t, 1 - t, 5}, {0, 0, -1}));
  return s;
}

// Three geometries in one BLAS at different heights and offsets, a hit group each (stride 1): geometry
// index, primitive index within the geometry and SBT record index all vary.
Scene multiGeometry() {
  Scene s;
  s.name = "multi_geometry";
  s.blases.push_back({{rightTriangle(0), quad(1), triangles({{2, 0, 2}, {3, 0, 2}, {2, 1, 2}, {3, 1, 2}, {2.5f, 2, 2}},
                                                            {0, 1, 2, 2, 1, 3, 2, 3, 4})}});
  s.instances.push_back({});
  s.hitGroups.assign(3, {});
  s.rays = downGrid(12, -0.5f, 3.5f);
  return s;
}

// Four instances of one BLAS: translated, rotated, non-uniformly scaled, mirrored (negative determinant),
// with custom indices 0, 1, 0x123456 and 0xFFFFFF and masks 0x01, 0x02, 0x04, 0xFF; rays with several
// cull masks, including bits above the low 8 (ignored).
Scene multiInstance() {
  Scene s;
  s.name = "multi_instance";
  s.smoke = true;
  s.blases.push_back({{quad(0)}});
  Instance a;
  a.transform = Transform::translation({0, 0, 0});
  a.customIndex = 0;
  a.mask = 0x01;
  Instance b;
  b.transform = Transform::rotation({0, 0, 1}, 30).then(Transform::translation({3, 0, 0}));
  b.customIndex = 1;
  b.mask = 0x02;
  Instance c;
  c.transform = Transform::scale({2.0f, 0.5f, 1.5f}).then(Transform::rotation({1, 1, 0}, 20)).then(Transform::translation({0, 3, 0}));
  c.customIndex = 0x123456;
  c.mask = 0x04;
  Instance d;
  d.transform = Transform::scale({-1.0f, 1.0f, 1.0f}).then(Transform::translation({4, 3, 0.5f}));  // mirrored
  d.customIndex = 0xFFFFFF;
  d.mask = 0xFF;
  s.instances = {a, b, c, d};
  s.hitGroups.push_back({});
  std::vector<Ray> grid = downGrid(14, -1.0f, 5.0f);
  // t-min 0, 0.5 or 1 in turn (every instance lies 3.8 or more below the rays' start): a t-min read wrongly,
  // or scaled, changes what a hit object and its executed shader report.
  for (size_t k = 0; k < grid.size(); ++k) grid[k].tMin = 0.5f * float(k % 3);
  for (uint32_t cull : {0xFFu, 0x01u, 0x06u, 0x08u, 0x1FEu}) {
    std::vector<Ray> rays = grid;
    for (Ray& r : rays) r.cullMask = cull;
    append(s.rays, rays);
  }
  return s;
}

// Triangles seen from behind and from the front, with the face-culling ray flags; the second instance
// flips facing, the third disables culling.
Scene facing() {
  Scene s;
  s.name = "facing_and_culling";
  s.blases.push_back({{rightTriangle(0)}});
  Instance plain, flipped, noCull;
  flipped.transform = Transform::translation({2, 0, 0});
  flipped.flags = kInstanceFlipFacing;
  noCull.transform = Transform::translation({4, 0, 0});
  noCull.flags = kInstanceCullDisable;
  s.instances = {plain, flipped, noCull};
  s.hitGroups.push_back({});
  std::vector<Ray> down, up;
  for (float x0 : {0.0f, 2.0f, 4.0f})
    for (glm::vec2 p : {glm::vec2{0.2f, 0.2f}, glm::vec2{0.3f, 0.6f}, glm::vec2{0.6f, 0.1f}}) {
      down.push_back(ray({x0 + p.x, p.y, 3}, {0, 0, -1}));
      up.push_back(ray({x0 + p.x, p.y, -3}, {0, 0, 1}));
    }
  for (uint32_t flags : {0u, uint32_t(kRayCullBackFacingTriangles), uint32_t(kRayCullFrontFacingTriangles)}) {
    append(s.rays, withFlags(down, flags));
    append(s.rays, withFlags(up, flags));
  }
  return s;
}

// Non-opaque geometry in front of opaque geometry, one scene per any-hit behaviour.
Scene anyHit(AnyHit behaviour, const char* name) {
  Scene s;
  s.name = name;
  // geometry 0: non-opaque quad at z = 1; geometry 1: opaque quad at z = 0 offset by 0.5 in x; geometry 2:
  // a second non-opaque quad at z = 2 over half of it.
  s.blases.push_back({{quad(1, false), triangles({{0.5f, 0, 0}, {1.5f, 0, 0}, {0.5f, 1, 0}, {1.5f, 1, 0}},
                                                  {0, 1, 2, 2, 1, 3}),
                       triangles({{0, 0, 2}, {0.5f, 0, 2}, {0, 1, 2}, {0.5f, 1, 2}}, {0, 1, 2, 2, 1, 3}, false)}});
  s.instances.push_back({});
  s.hitGroups = {{behaviour}, {behaviour}, {behaviour}};
  const std::vector<Ray> grid = downGrid(8, -0.2f, 1.7f);
  append(s.rays, grid);
  append(s.rays, withFlags(grid, kRayTerminateOnFirstHit));
  return s;
}

// Opacity: the ray flags Opaque / NoOpaque / CullOpaque / CullNoOpaque against geometry flags and the
// instance flags ForceOpaque / ForceNoOpaque; the any-hit program ignores everything, so opacity decides
// what is hit.
Scene opacity() {
  Scene s;
  s.name = "opacity_flags";
  s.blases.push_back({{quad(0, false), quad(-1, true)}});
  Instance plain, forceOpaque, forceNoOpaque;
  forceOpaque.transform = Transform::translation({2, 0, 0});
  forceOpaque.flags = kInstanceForceOpaque;
  forceNoOpaque.transform = Transform::translation({4, 0, 0});
  forceNoOpaque.flags = kInstanceForceNoOpaque;
  s.instances = {plain, forceOpaque, forceNoOpaque};
  s.hitGroups = {{AnyHit::Ignore}, {AnyHit::Ignore}};
  std::vector<Ray> base;
  for (float x0 : {0.0f, 2.0f, 4.0f})
    for (glm::vec2 p : {glm::vec2{0.3f, 0.3f}, glm::vec2{0.7f, 0.8f}}) base.push_back(ray({x0 + p.x, p.y, 3}, {0, 0, -1}));
  for (uint32_t flags : {0u, uint32_t(kRayOpaque), uint32_t(kRayNoOpaque), uint32_t(kRayCullOpaque),
                         uint32_t(kRayCullNoOpaque), uint32_t(kRaySkipTriangles)})
    append(s.rays, withFlags(base, flags));
  return s;
}

// Spheres inscribed in AABBs, through the suite's sphere intersection program: rays through the centre,
// off-centre, grazing, from inside (exit root, hit kind 1), and boxes that are not cubes.
Scene aabbSpheres() {
  Scene s;
  s.name = "aabb_spheres";
  s.smoke = true;
  s.blases.push_back({{Geometry{Aabbs{{{{0, 0, 0}, {1, 1, 1}}, {{2, 0, 0}, {4, 2, 2}}, {{0, 3, 0}, {1, 5, 0.5f}}}}, true}}});
  s.instances.push_back({});
  s.hitGroups.push_back({AnyHit::None, IntersectionProgram::Sphere});
  s.rays = downGrid(12, -0.5f, 5.0f);
  s.rays.push_back(ray({0.5f, 0.5f, 0.5f}, {0, 0, -1}));   // from the centre: exit root
  s.rays.push_back(ray({3, 1, 1}, {1, 0.5f, 0.25f}));      // from inside, oblique
  s.rays.push_back(ray({-2, 0.5f, 0.5f}, {1, 0, 0}));      // along the x axis through both spheres
  // tMin between the roots, 0.001 before the exit root (t0 = 2, t1 = 3): only the exit root counts, and a
  // tMin read 0.1% too large (3.003) must miss.
  s.rays.push_back(ray({0.5f, 0.5f, 3}, {0, 0, -1}, 2.999f, 1000.0f));
  return s;
}

// An AABB instance of its own BLAS, a triangle instance and two AABB instances of one two-geometry BLAS in
// one TLAS, with their own SBT record offsets (procedural hit groups: records 1 and 2, one per geometry of
// the shared BLAS, and 3); SkipTriangles and SkipAABBs select one kind. Boxes of different sizes in different
// BLASes, geometries and instances, and custom indices that differ from instance ids, so that an
// intersection shader looking its box up by the wrong index (instance id, custom index, geometry index)
// intersects another sphere.
Scene mixed() {
  Scene s;
  s.name = "mixed_triangles_aabbs";
  s.smoke = true;
  s.blases.push_back({{quad(0)}});
  s.blases.push_back({{Geometry{Aabbs{{{{0, 0, -0.5f}, {1, 1, 0.5f}}}}, true},
                       Geometry{Aabbs{{{{1.25f, 0, -0.3f}, {1.85f, 0.6f, 0.3f}}, {{0, 1.25f, -0.25f}, {0.5f, 1.75f, 0.25f}}}}, true}}});
  Instance tri;
  Instance box;
  box.blas = 1;
  box.sbtOffset = 1;
  box.transform = Transform::scale({1.5f, 1.5f, 1.5f}).then(Transform::translation({0.25f, 0.25f, 1}));
  box.customIndex = 7;
  Instance box2 = box;
  box2.transform = Transform::translation({4, 3, 1});
  box2.customIndex = 3;
  s.blases.push_back({{Geometry{Aabbs{{{{0, 0, -0.35f}, {0.7f, 0.7f, 0.35f}}}}, true}}});
  Instance first;  // instance 0: the geometry index 0 of the others, read as an instance id, names this BLAS
  first.blas = 2;
  first.sbtOffset = 3;
  first.transform = Transform::translation({-3, 0, 1});
  first.customIndex = 11;
  s.instances = {first, tri, box, box2};
  s.hitGroups = {{}, {AnyHit::None, IntersectionProgram::Sphere}, {AnyHit::None, IntersectionProgram::Sphere},
                 {AnyHit::None, IntersectionProgram::Sphere}};
  const std::vector<Ray> grid = downGrid(8, -0.2f, 2.0f);
  for (uint32_t flags : {0u, uint32_t(kRaySkipTriangles), uint32_t(kRaySkipAabbs)}) append(s.rays, withFlags(grid, flags));
  // The second AABB instance: its three spheres (x 4..5.85, y 3..4.75); the first: its sphere (x -3..-2.3).
  for (Ray r : downGrid(8, 0, 2.0f)) {
    r.origin += glm::vec3(3.9f, 2.9f, 0);
    s.rays.push_back(r);
  }
  for (Ray r : downGrid(4, 0, 0.8f)) {
    r.origin += glm::vec3(-3.05f, -0.05f, 0);
    s.rays.push_back(r);
  }
  // t-min 0, 0.5 or 1 in turn (everything lies 3.25 or more below the rays' start): a t-min read wrongly, or
  // scaled, in a sphere's closest-hit too, changes what is reported.
  for (size_t k = 0; k < s.rays.size(); ++k) s.rays[k].tMin = 0.5f * float(k % 3);
  return s;
}

// Rays that miss: pointing away, beyond tMax, stopped before tMin, masked out; with miss indices 0..2 and
// bits above the low 16 set (ignored).
Scene misses() {
  Scene s;
  s.name = "misses";
  s.smoke = true;
  s.blases.push_back({{quad(0)}});
  Instance in;
  in.mask = 0x10;
  s.instances = {in};
  s.hitGroups.push_back({});
  s.missCount = 3;
  const uint32_t missIndices[] = {0, 1, 2, 0x10001, 0xFFFF0002};
  int k = 0;
  for (uint32_t mi : missIndices) {
    Ray away = ray({0.5f, 0.5f, 1}, {0, 0, 1});
    Ray shortRay = ray({0.5f, 0.5f, 1}, {0, 0, -1}, 0.0f, 0.5f);
    Ray late = ray({0.5f, 0.5f, 1}, {0, 0, -1}, 1.5f, 10.0f);
    Ray masked = ray({0.5f, 0.5f, 1}, {0, 0, -1});
    masked.cullMask = 0xEF;
    Ray beside = ray({2.0f + k, 0.5f, 1}, {0, 0, -1});
    for (Ray* r : {&away, &shortRay, &late, &masked, &beside}) {
      r->missIndex = mi;
      s.rays.push_back(*r);
    }
    ++k;
  }
  return s;
}

// SBT record selection: instance offsets, ray offsets and strides (with bits above the low 4 set, which
// must be ignored) over a BLAS of two geometries; record = instance + ray offset + stride * geometry.
Scene sbtIndexing() {
  Scene s;
  s.name = "sbt_indexing";
  s.blases.push_back({{quad(0), quad(1)}});
  Instance a, b;
  b.transform = Transform::translation({2, 0, 0});
  b.sbtOffset = 5;
  s.instances = {a, b};
  s.hitGroups.assign(5 + 3 + 3 * 1 + 1, {});  // up to 5 + 3 + 3 * 1
  std::vector<Ray> base = {ray({0.3f, 0.3f, 5}, {0, 0, -1}), ray({2.6f, 0.6f, 5}, {0, 0, -1}),
                           ray({0.3f, 0.3f, 0.5f}, {0, 0, -1}), ray({2.3f, 0.7f, 0.5f}, {0, 0, -1})};
  const std::pair<uint32_t, uint32_t> offsetStride[] = {{0, 1}, {1, 1}, {2, 0}, {3, 3}, {0x12, 0x21}, {0xF3, 0x30}};
  for (auto [offset, stride] : offsetStride)
    for (Ray r : base) {
      r.sbtOffset = offset;
      r.sbtStride = stride;
      // Stride 0x30 & 0xF = 0: every geometry uses the same record.
      s.rays.push_back(r);
    }
  return s;
}

// tMin and tMax clipping: a stack of quads at z = 0, 1, 2; rays from z = 3 with intervals that exclude
// some of them, and hits exactly at tMin and at tMax (ambiguous by the spec's closed interval rules).
Scene tRange() {
  Scene s;
  s.name = "t_range";
  s.blases.push_back({{quad(0), quad(1), quad(2)}});
  s.instances.push_back({});
  s.hitGroups.assign(3, {});
  const std::pair<float, float> ranges[] = {{0, 100}, {1.5f, 100}, {0, 0.5f}, {1.5f, 2.5f}, {2.5f, 2.75f},
                                            {1, 100}, {0, 1}, {2, 2}, {0.25f, 0.75f}};
  for (auto [tmin, tmax] : ranges)
    for (glm::vec2 p : {glm::vec2{0.3f, 0.3f}, glm::vec2{0.8f, 0.6f}}) s.rays.push_back(ray({p.x, p.y, 3}, {0, 0, -1}, tmin, tmax));
  // Directions that are not unit length: t scales with 1/|d|.
  for (float len : {0.25f, 4.0f}) s.rays.push_back(ray({0.4f, 0.4f, 3}, {0, 0, -len}));
  return s;
}

// Oblique rays at several angles into a rotated, scaled instance: object-space origin and direction,
// both matrices and t in a non-trivial frame.
Scene oblique() {
  Scene s;
  s.name = "oblique_transformed";
  s.blases.push_back({{quad(0)}});
  Instance in;
  in.transform = Transform::scale({3, 2, 1}).then(Transform::rotation({1, 2, 3}, 40)).then(Transform::translation({1, -2, 0.5f}));
  in.customIndex = 42;
  s.instances = {in};
  s.hitGroups.push_back({});
  for (int i = 0; i < 64; ++i) {
    const float a = 0.1f * i, b = 0.07f * i;
    s.rays.push_back(ray({1 + 3 * std::cos(a), -2 + 3 * std::sin(b), 4}, {-std::cos(a) * 0.5f, -std::sin(b) * 0.5f - 0.1f, -1}));
  }
  return s;
}

std::vector<Scene> buildLibrary() {
  std::vector<Scene> scenes = {singleTriangle(),
          quadSharedEdge(),
          multiGeometry(),
          multiInstance(),
          facing(),
          anyHit(AnyHit::Accept, "any_hit_accept"),
          anyHit(AnyHit::Ignore, "any_hit_ignore"),
          anyHit(AnyHit::Terminate, "any_hit_terminate"),
          opacity(),
          aabbSpheres(),
          mixed(),
          misses(),
          sbtIndexing(),
          tRange(),
          oblique()};
  for (Scene& s : extremeScenes()) scenes.push_back(std::move(s));  // extreme_scenes.h
  return scenes;
}

}  // namespace

const std::vector<Scene>& sceneLibrary() {
  static const std::vector<Scene> scenes = buildLibrary();
  return scenes;
}

const Scene& sceneNamed(const std::string& name) {
  for (const Scene& s : sceneLibrary())
    if (s.name == name) return s;
  throw std::out_of_range("no scene named '" + name + "' in the scene library");
}

}  // namespace ser

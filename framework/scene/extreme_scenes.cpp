#include "framework/scene/extreme_scenes.h"

#include "framework/scene/builders.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/geometric.hpp>

namespace ser {
namespace {

// The square [x0, x0 + s] x [y0, y0 + s] at height z as two triangles sharing a diagonal, normal +z.
Geometry square(float x0, float y0, float s, float z) {
  return triangles({{x0, y0, z}, {x0 + s, y0, z}, {x0, y0 + s, z}, {x0 + s, y0 + s, z}}, {0, 1, 2, 2, 1, 3});
}

Ray ray(glm::vec3 origin, glm::vec3 direction, float tMin = 0.0f, float tMax = 1e30f) {
  return makeRay(origin, direction, tMin, tMax);
}

// n x n points over [lo, hi]^2, as (x, y), off-centre in their cells (0.37, 0.61) so that no point lies on
// the squares' diagonal x + y = 1 (those are the watertight_* and quad_shared_edge scenes' business).
std::vector<glm::vec2> grid(int n, float lo, float hi) {
  std::vector<glm::vec2> p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.push_back({lo + (hi - lo) * (i + 0.37f) / n, lo + (hi - lo) * (j + 0.61f) / n});
  return p;
}

// n unit vectors spread over the sphere (Fibonacci lattice), computed in double.
std::vector<glm::dvec3> sphereDirections(int n) {
  std::vector<glm::dvec3> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), a = golden * i;
    out.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  return out;
}

// Orients every face counter-clockwise seen from outside (normal away from the centroid at the origin),
// so that every shared edge appears in opposite orders in its two triangles: a closed, consistently wound
// mesh (raytraversal.adoc, Watertightness).
std::vector<uint32_t> outward(const std::vector<glm::vec3>& v, std::vector<uint32_t> idx) {
  for (size_t f = 0; f + 2 < idx.size(); f += 3) {
    const glm::dvec3 a(v[idx[f]]), b(v[idx[f + 1]]), c(v[idx[f + 2]]);
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0) std::swap(idx[f + 1], idx[f + 2]);
  }
  return idx;
}

// The cube [-1, 1]^3, 12 triangles.
Triangles cube() {
  Triangles t;
  for (int i = 0; i < 8; ++i) t.vertices.push_back({i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f});
  const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  std::vector<uint32_t> idx;
  for (const auto& q : faces) idx.insert(idx.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  t.indices = outward(t.vertices, idx);
  return t;
}

// The regular icosahedron (0, +-1, +-phi) and cyclic permutations, 20 triangles: the vertex triples at
// mutual distance 2.
Triangles icosahedron() {
  Triangles t;
  const float phi = float((1.0 + std::sqrt(5.0)) / 2.0);
  for (float a : {-1.0f, 1.0f})
    for (float b : {-phi, phi}) {
      t.vertices.push_back({0, a, b});
      t.vertices.push_back({a, b, 0});
      t.vertices.push_back({b, 0, a});
    }
  const auto edge = [&](uint32_t i, uint32_t j) { return std::abs(glm::distance(t.vertices[i], t.vertices[j]) - 2.0f) < 1e-3f; };
  std::vector<uint32_t> idx;
  for (uint32_t i = 0; i < 12; ++i)
    for (uint32_t j = i + 1; j < 12; ++j)
      for (uint32_t k = j + 1; k < 12; ++k)
        if (edge(i, j) && edge(j, k) && edge(i, k)) idx.insert(idx.end(), {i, j, k});
  t.indices = outward(t.vertices, idx);
  return t;
}

// Rays aimed at every edge (at 3 points along it) and every vertex of `mesh` (under `transform`), from
// `perTarget` directions each, starting 4 units away; the directions are scaled by 0.5, 1 and 3 in turn
// so that t is not the distance.
std::vector<Ray> raysAtEdgesAndVertices(const Triangles& mesh, const Transform& transform, int perEdge, int perVertex) {
  const auto world = [&](glm::dvec3 p) {
    glm::dvec3 w;
    for (int r = 0; r < 3; ++r)
      w[r] = transform.m[r][0] * p.x + transform.m[r][1] * p.y + transform.m[r][2] * p.z + transform.m[r][3];
    return w;
  };
  std::vector<glm::dvec3> targets;
  std::vector<int> counts;
  for (size_t f = 0; f < mesh.indices.size(); f += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = mesh.indices[f + e], b = mesh.indices[f + (e + 1) % 3];
      if (a > b) continue;  // each shared edge once
      for (double s : {0.25, 0.5, 0.8}) {
        targets.push_back(world(glm::mix(glm::dvec3(mesh.vertices[a]), glm::dvec3(mesh.vertices[b]), s)));
        counts.push_back(perEdge);
      }
    }
  for (const glm::vec3& v : mesh.vertices) {
    targets.push_back(world(glm::dvec3(v)));
    counts.push_back(perVertex);
  }
  int total = 0;
  for (int c : counts) total += c;
  const std::vector<glm::dvec3> dirs = sphereDirections(total);
  // Visit the lattice with a stride coprime to its size, so one target's rays come from far-apart
  // directions; each direction is turned to come from outside the (convex, centred) mesh.
  size_t stride = size_t(0.618 * total) | 1;
  while (std::gcd(stride, size_t(total)) != 1) stride += 2;
  const glm::dvec3 centre = world(glm::dvec3(0));
  std::vector<Ray> rays;
  size_t k = 0;
  for (size_t i = 0; i < targets.size(); ++i)
    for (int j = 0; j < counts[i]; ++j, ++k) {
      const double scale = k % 3 == 0 ? 1.0 : k % 3 == 1 ? 0.5 : 3.0;
      glm::dvec3 u = dirs[(k * stride) % dirs.size()];
      if (glm::dot(u, targets[i] - centre) < 0) u = -u;
      rays.push_back(ray(glm::vec3(targets[i] + 4.0 * u), glm::vec3(-u * scale)));
    }
  return rays;
}

// One uniform instance scale of the unit square, 1e-20 to 1e20 (and a rotated 1e15): world-space
// geometry, origins and t at that scale while the instance's object space stays near 1. One scene per
// scale: the reference's bounds for an instance of one scale against rays of another are loose enough to
// make every ray ambiguous. The 1e-20 one carries custom index 0xFFFFFF.
Scene instanceScale(const char* name, float scale, glm::vec3 offset, bool rotate, uint32_t customIndex) {
  Scene s;
  s.name = name;
  s.blases.push_back({{square(0, 0, 1, 0)}});
  Instance in;
  Transform t = Transform::scale(glm::vec3(scale));
  if (rotate) t = t.then(Transform::rotation({1, 2, 3}, 40));
  in.transform = t.then(Transform::translation(offset));
  in.customIndex = customIndex;
  s.instances.push_back(in);
  // The inverse (world-to-object) is representable at every scale here, but an implementation that inverts
  // through the float determinant (adjugate / det) over- or underflows when |det| leaves the float range.
  const auto& m = in.transform.m;
  const double det = double(m[0][0]) * (double(m[1][1]) * m[2][2] - double(m[1][2]) * m[2][1]) -
                     double(m[0][1]) * (double(m[1][0]) * m[2][2] - double(m[1][2]) * m[2][0]) +
                     double(m[0][2]) * (double(m[1][0]) * m[2][1] - double(m[1][1]) * m[2][0]);
  if (std::abs(det) > std::numeric_limits<float>::max() || std::abs(det) < std::numeric_limits<float>::min()) {
    char why[160];
    std::snprintf(why, sizeof why, "the instance transform's determinant (%.0e) is outside the float range", det);
    s.beyondFloat = why;
  }
  s.hitGroups.push_back({});
  const auto world = [&](glm::vec3 local) {
    glm::dvec3 w;
    for (int r = 0; r < 3; ++r)
      w[r] = double(in.transform.m[r][0]) * local.x + double(in.transform.m[r][1]) * local.y +
             double(in.transform.m[r][2]) * local.z + double(in.transform.m[r][3]);
    return glm::vec3(w);
  };
  const glm::vec3 down = world({0, 0, -1}) - world({0, 0, 0});
  for (glm::vec2 q : grid(6, -0.1f, 1.1f)) s.rays.push_back(ray(world({q.x, q.y, 5}), down));
  // Oblique, and a direction of length 1 whatever the scale (t then carries the scale).
  for (glm::vec2 q : grid(3, 0.1f, 0.9f)) {
    s.rays.push_back(ray(world({q.x - 1, q.y + 0.5f, 4}), world({1, -0.5f, -4}) - world({0, 0, 0})));
    s.rays.push_back(ray(world({q.x, q.y, 3}), glm::vec3(glm::normalize(glm::dvec3(down)))));
  }
  return s;
}

// Object-space geometry far from the origin (corner c = 1e6, 1e10 or 1e14, one scene each for the same
// reason as above; larger relative coordinates would overflow a float32 Woop evaluation of t, whose T is
// a product of three of them, ERROR_ANALYSIS.md s. 3.4) with the ray origins close to it. The squares
// are 2^-10 of their distance wide: the float object-space origin may be off by several u |o| (s. 2.2),
// so narrower geometry would be all uncertainty.
Scene farGeometry(const char* name, float c, float size) {
  Scene s;
  s.name = name;
  s.blases.push_back({{square(c, c, size, c)}});
  s.instances.push_back({});
  s.hitGroups.push_back({});
  for (glm::vec2 q : grid(6, -0.1f, 1.1f)) {
    s.rays.push_back(ray({c + q.x * size, c + q.y * size, c + 5 * size}, {0, 0, -1}));
    s.rays.push_back(ray({c + q.x * size, c + q.y * size, c + 5 * size}, {0.1f, -0.05f, -1}));
  }
  return s;
}

// The unit square under an instance translated by 1e3: the float world-to-object transform's error at
// that distance decides how much is certain.
Scene farInstance() {
  Scene s;
  s.name = "extreme_far_instance";
  s.blases.push_back({{square(0, 0, 1, 0)}});
  Instance in;
  in.transform = Transform::translation({1e3f, 1e3f, 0});
  s.instances.push_back(in);
  s.hitGroups.push_back({});
  for (glm::vec2 q : grid(7, -0.1f, 1.1f)) s.rays.push_back(ray({1e3f + q.x, 1e3f + q.y, 5}, {0, 0, -1}));
  return s;
}

// Direction lengths from 1e-10 to 1e10 (t is parametric in the given direction: t = distance / |d|),
// straight and oblique, into the unit square and into a rotated, scaled instance of it; plus directions
// whose components differ by 10 orders of magnitude.
Scene directionLengths() {
  Scene s;
  s.name = "extreme_direction_lengths";
  s.blases.push_back({{square(0, 0, 1, 0)}});
  Instance plain, turned;
  turned.transform = Transform::scale({2, 2, 2}).then(Transform::rotation({1, 1, 0}, 30)).then(Transform::translation({5, 0, 0}));
  s.instances = {plain, turned};
  s.hitGroups.push_back({});
  const float lengths[] = {1e-10f, 1e-6f, 1e-3f, 1e3f, 1e6f, 1e10f};
  for (float len : lengths) {
    for (glm::vec2 q : grid(3, 0.1f, 0.9f)) s.rays.push_back(ray({q.x, q.y, 3}, {0, 0, -len}));
    s.rays.push_back(ray({0.2f, 0.7f, 3}, glm::vec3{0.1f, -0.1f, -1} * len));
    s.rays.push_back(ray({0.5f, 0.5f, -2}, glm::vec3{0.05f, 0.02f, 1} * len));  // from behind
    s.rays.push_back(ray({5.5f, 1.0f, 4}, glm::vec3{0, 0, -1} * len));           // the rotated instance
    s.rays.push_back(ray({5.0f, 0.5f, 4}, glm::vec3{0.2f, 0.1f, -1} * len));
  }
  for (float tiny : {1e-10f, 1e-5f})
    for (glm::vec2 q : grid(2, 0.2f, 0.8f)) {
      s.rays.push_back(ray({q.x, q.y, 2}, {tiny, -tiny, -1}));
      s.rays.push_back(ray({q.x, q.y, 2}, {tiny * 1e10f, 0, -1e10f}));
    }
  return s;
}

// The t interval's edges on a triangle hit at t = 3 exactly and a sphere hit at t = 2 exactly (the sphere
// program's candidates use the closed interval): tMin 0, tMin == tMax, tMin and tMax one float step
// either side of the hit, exactly at it (ambiguous), FLT_MAX, +infinity (valid: VUID-06356/-06358 only
// exclude negative values and NaN), and origins on the surface with tMin 0.
Scene tRangeEdges() {
  Scene s;
  s.name = "extreme_t_range";
  s.smoke = true;
  s.blases.push_back({{square(0, 0, 1, 0), square(0, 0, 1, -1)}});
  s.blases.push_back({{Geometry{Aabbs{{{{2, 0, 0}, {3, 1, 1}}}}, true}}});
  Instance tri, sph;
  sph.blas = 1;
  sph.sbtOffset = 2;
  s.instances = {tri, sph};
  s.hitGroups = {{}, {}, {AnyHit::None, IntersectionProgram::Sphere}};
  const float inf = std::numeric_limits<float>::infinity(), big = std::numeric_limits<float>::max();
  const auto below = [](float t) { return std::nextafter(t, 0.0f); };
  const auto above = [](float t) { return std::nextafter(t, 1e30f); };
  for (auto [x0, hit] : {std::pair{0.0f, 3.0f}, std::pair{2.0f, 2.0f}}) {
    const std::pair<float, float> ranges[] = {
        {0, 10},          {0, big},           {0, inf},           {hit, hit},        {0, 0},
        {hit, 10},        {0, hit},           {below(hit), 10},   {above(hit), 10},  {0, below(hit)},
        {0, above(hit)},  {below(hit), above(hit)}, {hit - 1e-3f, hit + 1e-3f}, {hit + 1e-3f, inf},
        {big, inf},       {inf, inf},         {1e30f, big},       {0, hit - 1e-3f}};
    for (auto [lo, hi] : ranges)
      for (glm::vec2 q : {glm::vec2{0.5f, 0.5f}, glm::vec2{0.45f, 0.55f}})
        s.rays.push_back(ray({x0 + q.x, q.y, 3}, {0, 0, -1}, lo, hi));
  }
  // Origins on the triangle's surface, tMin 0: the hit at t = 0 is outside (tMin, tMax) exactly but
  // within the t error of tMin, and the square below is hit at t = 1.
  for (glm::vec2 q : {glm::vec2{0.3f, 0.3f}, glm::vec2{0.7f, 0.6f}}) {
    s.rays.push_back(ray({q.x, q.y, 0}, {0, 0, -1}, 0, 10));
    s.rays.push_back(ray({q.x, q.y, 0}, {0, 0, 1}, 0, 10));
    s.rays.push_back(ray({q.x, q.y, 0}, {0, 0, -1}, 1e-3f, 10));
  }
  return s;
}

// Instance values at the ends of their ranges: custom index 0xFFFFFF and 0x800000, masks 0, 0x80 and
// 0xFF, with cull masks 0, 0x7F, 0x80,
// 0xFF and values with only bits above the low 8 set (ignored).
Scene values() {
  Scene s;
  s.name = "extreme_values";
  s.blases.push_back({{square(0, 0, 1, 0)}});
  Instance full, hidden, high;
  full.customIndex = 0xFFFFFF;
  full.mask = 0xFF;
  hidden.customIndex = 0x123456;
  // Mask 0: never visible to any ray. Last in the TLAS: lavapipe 26.1.6 segfaults when a mask-0 instance
  // is followed by another (README, "Driver and compiler issues found").
  hidden.mask = 0x00;
  hidden.transform = Transform::translation({0, 0, 1});  // in front of `full`: a ray that hits it is wrong
  high.customIndex = 0x800000;
  high.mask = 0x80;
  high.transform = Transform::translation({0, 0, 0.5f});
  s.instances = {full, high, hidden};
  s.hitGroups.push_back({});
  for (uint32_t cull : {0xFFu, 0x7Fu, 0x80u, 0x00u, 0x100u, 0xFFFFFF00u, 0xFFFFFFFFu, 0x17Fu})
    for (glm::vec2 q : grid(2, 0.2f, 0.8f)) {
      Ray r = ray({q.x, q.y, 3}, {0, 0, -1});
      r.cullMask = cull;
      s.rays.push_back(r);
    }
  return s;
}

// A closed cube: rays at its 18 shared edges (12 cube edges and 6 face diagonals) and its 8 vertices
// from many directions; no ray may pass through the near surface and hit only the far one.
Scene watertightCube() {
  Scene s;
  s.name = "watertight_cube";
  s.blases.push_back({{Geometry{cube(), true}}});
  s.instances.push_back({});
  s.hitGroups.push_back({});
  s.rays = raysAtEdgesAndVertices(s.blases[0].geometries[0].triangles(), Transform::identity(), 3, 6);
  return s;
}

// A closed icosahedron, rotated and translated: rays at its 30 edges and 12 vertices.
Scene watertightIcosahedron() {
  Scene s;
  s.name = "watertight_icosahedron";
  s.blases.push_back({{Geometry{icosahedron(), true}}});
  Instance in;
  in.transform = Transform::rotation({1, 2, 3}, 25).then(Transform::translation({0.5f, -0.25f, 2}));
  s.instances.push_back(in);
  s.hitGroups.push_back({});
  s.rays = raysAtEdgesAndVertices(s.blases[0].geometries[0].triangles(), in.transform, 2, 5);
  return s;
}

// Rays in a triangle's plane (det exactly 0: never a hit in exact arithmetic, anything in float) and
// nearly in it, crossing it at t up to 1e7: the plane-crossing t is the most error-sensitive value there
// is. An axis-aligned square and a rotated one.
Scene grazing() {
  Scene s;
  s.name = "grazing_rays";
  s.blases.push_back({{square(0, 0, 1, 0)}});
  Instance flat, turned;
  turned.transform = Transform::rotation({1, 0, 0}, 30).then(Transform::translation({3, 0, 0}));
  s.instances = {flat, turned};
  s.hitGroups.push_back({});
  // In the plane of the flat square: from outside, from inside, along the shared diagonal.
  for (float y : {0.25f, 0.5f, 0.75f}) {
    s.rays.push_back(ray({-1, y, 0}, {1, 0, 0}));
    s.rays.push_back(ray({-1, y, 0}, {1, 0.3f, 0}));
    s.rays.push_back(ray({0.5f, y, 0}, {-1, 0.1f, 0}));
  }
  s.rays.push_back(ray({1.5f, -0.5f, 0}, {-1, 1, 0}));  // along the diagonal (1,0)-(0,1), beyond it
  s.rays.push_back(ray({2, -1, 0}, {-1, 1, 0}));
  // Nearly in the plane, from above: slopes 1e-1 to 1e-7.
  for (float slope : {1e-1f, 1e-2f, 1e-3f, 1e-4f, 1e-5f, 1e-7f})
    for (float y : {0.3f, 0.6f}) {
      s.rays.push_back(ray({-0.5f, y, 0.6f * slope}, {1, 0, -slope}));   // crosses at x = 0.1
      s.rays.push_back(ray({-0.5f, y, 1.2f * slope}, {1, 0.1f, -slope}));  // crosses at x = 0.7
    }
  // The rotated square's plane contains (3 + x, y cos 30, y sin 30), normal (0, -sin 30, cos 30): rays in
  // it, and rays starting slope below it and rising 2 slope per unit of x, crossing it at x = 3.3.
  const float c = std::cos(float(std::numbers::pi / 6)), sn = std::sin(float(std::numbers::pi / 6));
  for (float y : {0.3f, 0.6f}) {
    s.rays.push_back(ray({2, y * c, y * sn}, {1, 0, 0}));
    for (float slope : {1e-2f, 1e-4f, 1e-6f})
      s.rays.push_back(ray({2.8f, y * c + slope * sn, y * sn - slope * c}, {1, slope * sn * -2, slope * c * 2}));
  }
  return s;
}

// Zero-area triangles (a repeated vertex: every float evaluation of the area is exactly 0, so the spec's
// "a == 0: unconditionally culled" applies whatever the precision) over a square: rays through them,
// through their vertices and along their "edges" must hit the square behind, never them. Repetition both
// by index and by equal positions under different indices, plain and under a rotated instance.
Scene degenerate() {
  Scene s;
  s.name = "degenerate_triangles";
  const std::vector<glm::vec3> v = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}, {0.5f, 0.5f, 1}};
  // v[4] equals v[1] in position. Triangles: (0,0,1) (0,1,1) (1,0,0) (2,2,2) (1,4,3): 1 and 4 coincide,
  // (3,5,3), (0,3,0).
  Geometry zero = triangles(v, {0, 0, 1, 0, 1, 1, 1, 0, 0, 2, 2, 2, 1, 4, 3, 3, 5, 3, 0, 3, 0});
  s.blases.push_back({{zero, square(0, 0, 1, 0)}});
  Instance plain, turned;
  turned.transform = Transform::rotation({0, 1, 1}, 35).then(Transform::translation({3, 0, 0}));
  s.instances = {plain, turned};
  s.hitGroups.assign(2, {});
  const auto add = [&](glm::vec3 o, glm::vec3 d) { s.rays.push_back(ray(o, d)); };
  for (glm::vec2 q : grid(6, 0.05f, 0.95f)) add({q.x, q.y, 3}, {0, 0, -1});
  for (glm::vec3 p : v) add({p.x, p.y, 3}, {0, 0, -1});                       // through the vertices
  for (float t : {0.25f, 0.5f, 0.75f}) add({t, 0, 3}, {0, 0, -1});            // along "edges"
  for (float t : {0.25f, 0.5f, 0.75f}) add({t, t, 3}, {0, 0, -1});
  for (float t : {0.3f, 0.6f}) add({t, 1 - t, 3}, {0.01f, 0.02f, -1});
  // Through the rotated instance: from far above its location, down with a tilt.
  for (glm::vec2 q : grid(4, 0.1f, 0.9f)) add({3 + q.x, q.y, 5}, {0, 0.3f, -1});
  return s;
}

}  // namespace

std::vector<Scene> extremeScenes() {
  std::vector<Scene> scenes = {instanceScale("extreme_instance_scale_1em20", 1e-20f, {0, 0, 0}, false, 0xFFFFFF),
          instanceScale("extreme_instance_scale_1em10", 1e-10f, {1e-9f, 0, 0}, false, 1),
          instanceScale("extreme_instance_scale_1e10", 1e10f, {0, 1e11f, 0}, false, 2),
          instanceScale("extreme_instance_scale_1e20", 1e20f, {0, -3e20f, 0}, false, 3),
          instanceScale("extreme_instance_scale_1e15_rotated", 1e15f, {5e16f, 5e16f, 0}, true, 4),
          farGeometry("extreme_far_geometry_1e6", 1e6f, 0x1p10f),
          farGeometry("extreme_far_geometry_1e10", 1e10f, 0x1p23f),
          farGeometry("extreme_far_geometry_1e14", 1e14f, 0x1p37f),
          farInstance(),
          directionLengths(),
          tRangeEdges(),
          values(),
          watertightCube(),
          watertightIcosahedron(),
          grazing(),
          degenerate()};
  for (Scene& s : scenes) s.extreme = true;
  return scenes;
}

}  // namespace ser

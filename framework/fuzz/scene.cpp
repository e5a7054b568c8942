#include "framework/fuzz/scene.h"

#include <cmath>
#include <stdexcept>

#include "framework/reference/outcome.h"
#include "framework/reference/trace.h"
#include "framework/scene/library.h"

namespace ser::fuzz {

const Scene& fuzzScene() {
  static const Scene scene = [] {
    Scene s;
    for (const Scene& l : sceneLibrary())
      if (l.name == "mixed_triangles_aabbs") s = l;
    if (s.instances.size() != 4) throw std::logic_error("fuzz scene: mixed_triangles_aabbs has changed");
    s.name = "fuzz_mixed";
    s.rays.clear();
    // Instances: 0 a sphere (own BLAS), 1 the quad, 2 and 3 the two-geometry sphere BLAS.
    const uint32_t masks[4] = {0x01, 0x02, 0x04, 0x88}, offsets[4] = {4, 0, 8, 8};
    for (size_t i = 0; i < 4; ++i) {
      s.instances[i].mask = masks[i];
      s.instances[i].sbtOffset = offsets[i];
    }
    // The quad, placed by a rotation, a scale and a move (the library has it untransformed), with a custom index
    // unlike its instance id and geometry index: a driver that reads a world-space value for an object-space one, or
    // one index for another, then gives another word (ser-mutate's builtin.* survived on the library's quad).
    s.instances[1].transform = Transform::rotation({0, 0, 1}, 30).then(Transform::scale({1.25f, 0.8f, 1.5f}))
                                   .then(Transform::translation({0.5f, -0.25f, 0.5f}));
    s.instances[1].customIndex = 5;
    s.hitGroups.clear();
    for (uint32_t k = 0; k < 16; ++k)
      s.hitGroups.push_back({k % 2 ? AnyHit::Accept : AnyHit::None,
                             k < 4 ? IntersectionProgram::None : IntersectionProgram::Sphere});
    s.missCount = kFuzzMissRecords;
    return s;
  }();
  return scene;
}

namespace {

// Valid ray flags (Vulkan VUIDs of OpTraceRayKHR: at most one of the opacity flags, of the facing culls, of the
// primitive skips, and no facing cull with SkipTriangles).
uint32_t drawFlags(Rng& rng, bool skips) {
  static constexpr uint32_t opacity[] = {0, 0, kRayOpaque, kRayNoOpaque, kRayCullOpaque, kRayCullNoOpaque};
  static constexpr uint32_t facing[] = {0, 0, kRayCullBackFacingTriangles, kRayCullFrontFacingTriangles};
  static constexpr uint32_t skip[] = {0, 0, 0, 0, kRaySkipTriangles, kRaySkipAabbs};
  uint32_t f = opacity[rng.below(6)] | (skips ? skip[rng.below(6)] : 0u);
  if (!(f & kRaySkipTriangles)) f |= facing[rng.below(4)];
  if (rng.percent(25)) f |= kRayTerminateOnFirstHit;
  if (rng.percent(30)) f |= kRaySkipClosestHitShader;
  return f;
}

bool oneOutcome(const Ray& r, HitRecord* out) {
  const RayOutcome o = traceReference(fuzzScene(), r);
  if (o.ambiguous() || !o.watertightnessViolations.empty()) return false;
  if (out) *out = o.acceptable[0];
  return true;
}

}  // namespace

Ray drawArguments(Rng& rng, bool skips) {
  static constexpr uint32_t culls[] = {0xFF, 0xFF, 0x01, 0x02, 0x04, 0x08, 0x80, 0x06, 0x8D, 0x1FE, 0xFF00, 0};
  static constexpr uint32_t high[] = {0, 0, 0, 0x10, 0x30, 0xFFF0};
  Ray r;
  r.flags = drawFlags(rng, skips);
  r.cullMask = culls[rng.below(12)];
  r.sbtOffset = rng.below(4) | high[rng.below(6)];
  r.sbtStride = rng.below(4) | high[rng.below(6)];
  r.missIndex = rng.below(kFuzzMissRecords) | (rng.percent(20) ? 0x10000u * (1 + rng.below(0x7FFF)) : 0u);
  return r;
}

HitRecord referenceOutcome(const Ray& ray) {
  HitRecord h;
  if (!oneOutcome(ray, &h)) throw std::logic_error("fuzz: a picked ray has more than one outcome");
  return h;
}

glm::vec3 quadPoint(Rng& rng) {
  const Scene& s = fuzzScene();
  const Instance& quad = s.instances[1];
  const Triangles& t = s.blases[quad.blas].geometries[0].triangles();
  const uint32_t tri = rng.below(static_cast<uint32_t>(t.indices.size() / 3));
  float u = rng.uniform(0.05f, 0.95f), v = rng.uniform(0.05f, 0.95f);
  if (u + v > 0.95f) {  // fold into the triangle, away from its long edge
    u = 0.95f - u;
    v = 0.95f - v;
  }
  const glm::vec3 a = t.vertices[t.indices[3 * tri]], b = t.vertices[t.indices[3 * tri + 1]], c = t.vertices[t.indices[3 * tri + 2]];
  const glm::vec3 p = a + u * (b - a) + v * (c - a);
  glm::vec3 w;
  for (int r = 0; r < 3; ++r) w[r] = quad.transform.m[r][0] * p.x + quad.transform.m[r][1] * p.y + quad.transform.m[r][2] * p.z + quad.transform.m[r][3];
  return w;
}

std::optional<Ray> pickRay(Rng& rng, uint32_t fixed, const Ray& like, bool determinate, bool skips, const glm::vec3* aim) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    Ray r = drawArguments(rng, skips);
    if (fixed & kLitFlags) r.flags = like.flags;
    if (fixed & kLitCull) r.cullMask = like.cullMask;
    if (fixed & kLitOffset) r.sbtOffset = like.sbtOffset;
    if (fixed & kLitStride) r.sbtStride = like.sbtStride;
    if (fixed & kLitMiss) r.missIndex = like.missIndex;
    // Over the scene (x -3.5..6.5, y -0.5..5), down from z 5 or up from z -3, tilted by up to 0.25.
    const bool down = rng.percent(75);
    r.origin = {rng.uniform(-3.5f, 6.5f), rng.uniform(-0.5f, 5.0f), down ? 5.0f : -3.0f};
    r.direction = {rng.uniform(-0.25f, 0.25f), rng.uniform(-0.25f, 0.25f), down ? -1.0f : 1.0f};
    if (aim) {  // through the point, from above or below it
      r.direction = {rng.uniform(-0.1f, 0.1f), rng.uniform(-0.1f, 0.1f), down ? -1.0f : 1.0f};
      const float t = (aim->z - r.origin.z) / r.direction.z;
      r.origin.x = aim->x - t * r.direction.x;
      r.origin.y = aim->y - t * r.direction.y;
    }
    if (rng.percent(20)) r.direction *= rng.uniform(0.25f, 4.0f);  // not normalized: t scales
    static constexpr float tMins[] = {0.0f, 0.0f, 0.5f, 1.0f, 3.9f};
    r.tMin = tMins[rng.below(5)];
    r.tMax = rng.percent(70) ? 1000.0f : rng.uniform(4.0f, 8.0f);
    if (!determinate) return r;
    HitRecord h;
    if (!oneOutcome(r, &h)) continue;
    // The margin: the same single outcome with the ray moved by 1e-3 (origin, direction) and the t bounds by 0.1%.
    bool stable = true;
    for (int k = 0; k < 6 && stable; ++k) {
      Ray m = r;
      const float e = (k % 2 ? 1.0f : -1.0f) * 1e-3f;
      if (k < 2) m.origin += glm::vec3(e, -e, 0);
      else if (k < 4) m.direction += glm::vec3(-e, e, 0) * std::abs(r.direction.z);
      else { m.tMin = r.tMin * (1 + e); m.tMax = r.tMax * (1 + e); }
      HitRecord g;
      stable = oneOutcome(m, &g) && sameOutcome(g, h);
    }
    if (stable) return r;
  }
  return std::nullopt;
}

}  // namespace ser::fuzz

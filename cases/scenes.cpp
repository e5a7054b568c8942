// scene.<name>: every scene of the library traced through the capture pipeline (core ray tracing only) and
// compared ray by ray with the reference model: the check that the reference, the scene builders and the
// engine agree with a real driver before any SER case relies on them.
#include <cstring>

#include "framework/capture/capture.h"
#include "framework/compare/error_stats.h"
#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/reference/tolerance.h"
#include "framework/reference/trace.h"
#include "framework/scene/library.h"

namespace ser {
namespace {

bool bitEqual(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool isProcedural(const Scene& scene, const CaptureRecord& r) {
  if (r.instanceId >= scene.instances.size()) return false;
  const Blas& blas = scene.blases.at(scene.instances[r.instanceId].blas);
  return r.geometryIndex < blas.geometries.size() && !blas.geometries[r.geometryIndex].isTriangles();
}

// Per-field error of `got` against the acceptable outcome it matched.
void addErrors(ErrorStats& stats, const HitRecord& e, const HitRecord& g, const Tolerances& tol) {
  if (!e.hit) return;
  stats.add("t", e.t, g.t, tol.t);
  for (uint32_t i = 0; i < e.attributeCount; ++i) stats.add(e.triangle ? "barycentrics" : "sphere_normal", e.attributes[i], g.attributes[i], tol.attributes[i]);
  for (int k = 0; k < 3; ++k) {
    stats.add("object_origin", e.objectOrigin[k], g.objectOrigin[k], tol.objectOrigin[k]);
    stats.add("object_direction", e.objectDirection[k], g.objectDirection[k], tol.objectDirection[k]);
    for (int c = 0; c < 4; ++c) {
      stats.add("object_to_world", e.objectToWorld[c][k], g.objectToWorld[c][k], tol.objectToWorld[c][k]);
      stats.add("world_to_object", e.worldToObject[c][k], g.worldToObject[c][k], tol.worldToObject[c][k]);
    }
  }
}

// The ray-level built-ins are the ray's own arguments, passed through unchanged.
void checkRayBuiltins(Expectations& expect, size_t i, const Ray& ray, const CaptureRecord& r) {
  expect.equalHex(i, "gl_IncomingRayFlagsEXT", ray.flags, r.rayFlags);
  expect.check();
  if (!bitEqual(r.tMin, ray.tMin)) expect.mismatch(i, "gl_RayTminEXT", "expected " + std::to_string(ray.tMin) + ", got " + std::to_string(r.tMin));
  const float* want[2] = {&ray.origin.x, &ray.direction.x};
  const float* got[2] = {r.worldOrigin, r.worldDirection};
  const char* names[2] = {"gl_WorldRayOriginEXT", "gl_WorldRayDirectionEXT"};
  for (int v = 0; v < 2; ++v)
    for (int k = 0; k < 3; ++k) {
      expect.check();
      if (!bitEqual(got[v][k], want[v][k]))
        expect.mismatch(i, std::string(names[v]) + "[" + std::to_string(k) + "]",
                        "expected " + std::to_string(want[v][k]) + ", got " + std::to_string(got[v][k]));
    }
  expect.check();
  const float tMax = r.shader == kCaptureHit ? r.t : ray.tMax;  // in closest-hit, tMax is the hit's t
  if (!bitEqual(r.tMax, tMax))
    expect.mismatch(i, "gl_RayTmaxEXT", "expected " + std::to_string(tMax) + ", got " + std::to_string(r.tMax));
}

Result runScene(Session& session, const Scene& scene) {
  const std::vector<CaptureRecord> records = captureScene(session, scene);
  Expectations expect;
  ErrorStats stats;
  size_t ambiguous = 0, hits = 0;
  for (size_t i = 0; i < scene.rays.size(); ++i) {
    const Ray& ray = scene.rays[i];
    const CaptureRecord& r = records[i];
    const RayOutcome outcome = traceReference(scene, ray);
    ambiguous += outcome.ambiguous();
    if (r.shader == kCaptureNone) {
      // Only a hit with SkipClosestHitShader runs no shader at all.
      const bool allowed = (ray.flags & kRaySkipClosestHitShader) &&
                           std::all_of(outcome.acceptable.begin(), outcome.acceptable.end(), [](const HitRecord& h) { return h.hit; });
      expect.check();
      if (!allowed) expect.mismatch(i, "shader", "neither closest-hit nor miss ran");
      continue;
    }
    if (r.shader != kCaptureHit && r.shader != kCaptureMiss) {
      expect.mismatch(i, "shader", "record not written (" + std::to_string(r.shader) + ")");
      continue;
    }
    checkRayBuiltins(expect, i, ray, r);
    const HitRecord got = toHitRecord(r, isProcedural(scene, r));
    hits += got.hit;
    std::string why;
    expect.check();
    if (!matchesAny(scene, ray, outcome, got, &why)) {
      expect.mismatch(i, "outcome", why);
      continue;
    }
    for (const HitRecord& e : outcome.acceptable) {
      const Tolerances tol = tolerancesFor(scene, ray, e);
      if (matches(e, got, tol, nullptr)) {
        addErrors(stats, e, got, tol);
        break;
      }
    }
  }
  Result result = expect.result();
  const std::string counts = std::to_string(scene.rays.size()) + " rays (" + std::to_string(hits) + " hits, " +
                             std::to_string(ambiguous) + " ambiguous)";
  result.message = counts + ", " + result.message;
  if (expect.ok() && !stats.fields().empty()) result.message += "; largest error: " + stats.summary();
  result.errors = std::make_shared<const ErrorStats>(std::move(stats));
  return result;
}

std::vector<Case> sceneFamily() {
  std::vector<Case> cases;
  for (const Scene& scene : sceneLibrary())
    cases.push_back({"scene." + scene.name, {Feature::RayTracingPipeline}, nullptr,
                     [&scene](Session& s) { return runScene(s, scene); }});
  return cases;
}

}  // namespace
SER_FAMILY(sceneFamily);
}  // namespace ser

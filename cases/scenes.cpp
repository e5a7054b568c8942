// scene.<name>: every scene of the library traced through the capture pipeline (core ray tracing only) and
// compared ray by ray with the reference model: the check that the reference, the scene builders and the
// engine agree with a real driver before any SER case relies on them.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "framework/capture/capture.h"
#include "framework/capture/ray_builtins.h"
#include "framework/compare/error_stats.h"
#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/core/session.h"
#include "framework/reference/tolerance.h"
#include "framework/reference/trace.h"
#include "framework/scene/library.h"

namespace ser {
namespace {

bool isProcedural(const Scene& scene, const CaptureRecord& r) {
  if (r.instanceId >= scene.instances.size()) return false;
  const Blas& blas = scene.blases.at(scene.instances[r.instanceId].blas);
  return r.geometryIndex < blas.geometries.size() && !blas.geometries[r.geometryIndex].isTriangles();
}

double maxAbs(glm::dvec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Per-field error of `got` against the acceptable outcome it matched, each against the field's magnitude
// scale (error_stats.h): |t|; 1 for barycentrics (in [0, 1]) and unit normals; the max norm of a vector;
// for a matrix, the largest entry of its 3x3 part (columns 0-2) or of its translation (column 3).
void addErrors(ErrorStats& stats, const HitRecord& e, const HitRecord& g, const Tolerances& tol) {
  if (!e.hit) return;
  stats.add("t", e.t, g.t, tol.t, std::abs(e.t));
  for (uint32_t i = 0; i < e.attributeCount; ++i)
    stats.add(e.triangle ? "barycentrics" : "sphere_normal", e.attributes[i], g.attributes[i], tol.attributes[i], 1.0);
  const auto scales = [](const glm::dmat4x3& m) {
    return std::pair{std::max({maxAbs(m[0]), maxAbs(m[1]), maxAbs(m[2])}), maxAbs(m[3])};
  };
  const auto [o2wLinear, o2wTranslation] = scales(e.objectToWorld);
  const auto [w2oLinear, w2oTranslation] = scales(e.worldToObject);
  for (int k = 0; k < 3; ++k) {
    stats.add("object_origin", e.objectOrigin[k], g.objectOrigin[k], tol.objectOrigin[k], maxAbs(e.objectOrigin));
    stats.add("object_direction", e.objectDirection[k], g.objectDirection[k], tol.objectDirection[k],
              maxAbs(e.objectDirection));
    for (int c = 0; c < 4; ++c) {
      stats.add("object_to_world", e.objectToWorld[c][k], g.objectToWorld[c][k], tol.objectToWorld[c][k],
                c < 3 ? o2wLinear : o2wTranslation);
      stats.add("world_to_object", e.worldToObject[c][k], g.worldToObject[c][k], tol.worldToObject[c][k],
                c < 3 ? w2oLinear : w2oTranslation);
    }
  }
}

Result runScene(Session& session, const Scene& scene) {
  const std::vector<CaptureRecord> records = captureScene(session, scene);
  Expectations expect;
  ErrorStats stats;
  size_t ambiguous = 0, hits = 0, leaks = 0;
  std::string leakRays;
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
    checkRayBuiltins(expect, i, ray, r, ray.flags, ray.tMax);
    const HitRecord got = toHitRecord(r, isProcedural(scene, r));
    hits += got.hit;
    std::string why;
    expect.check();
    if (!matchesAny(scene, ray, outcome, got, &why)) {
      RayOutcome leak;
      leak.acceptable = outcome.watertightnessViolations;
      if (!leak.acceptable.empty() && matchesAny(scene, ray, leak, got, nullptr)) {
        // Conformant (watertightness is a "should") but a leak through a shared edge.
        if (leaks++ < 3) leakRays += (leakRays.empty() ? "" : ", ") + std::to_string(i);
        continue;
      }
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
  if (expect.ok() && leaks) {
    // raytraversal.adoc, Watertightness: "should not ... miss when a ray intersects a shared edge".
    result.status = Status::QualityWarning;
    result.message = std::to_string(leaks) + " rays passed between two triangles through their shared edge (rays " +
                     leakRays + (leaks > 3 ? ", ..." : "") + "); " + result.message;
  }
  result.errors = std::make_shared<const ErrorStats>(std::move(stats));
  return beyondFloat(std::move(result), scene.beyondFloat);
}

std::vector<Case> sceneFamily() {
  std::vector<Case> cases;
  for (const Scene& scene : sceneLibrary()) {
    FeatureSet features{Feature::RayTracingPipeline};
    if (skipsPrimitives(scene)) features.add(Feature::PrimitiveCulling);
    cases.push_back({{.root = Root::Scene, .scene = &scene}, features, nullptr, captureModules,
                     [&scene](Session& s) { return runScene(s, scene); }});
  }
  return cases;
}

}  // namespace
SER_FAMILY(sceneFamily);
}  // namespace ser

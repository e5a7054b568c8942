// ser.<d>.skip_closest_hit.execute: a row ray (framework/ser/row.h) traced into a hit object with
// gl_RayFlagsSkipClosestHitShaderEXT | gl_RayFlagsOpaqueEXT, then executed. core.skip_closest_hit.trace: the
// same ray through traceRayEXT, which must skip the closest-hit of a hit (and still run the miss of a miss).
//
// The reading (README, "Readings"): executing the traced hit runs its hit group's closest-hit. The flag is a
// traversal-time instruction to the call that would invoke the closest-hit: SPV_KHR_ray_tracing, RayFlags
// SkipClosestHitShaderKHR, for OpTraceRayKHR. OpHitObjectTraceRayEXT never invokes a closest-hit ("triggers
// execution on any-hit or intersection shaders"), and OpHitObjectExecuteShaderEXT "Executes the closest-hit or
// miss shader as encoded in the hit object", naming exactly two cases where nothing runs: an empty object
// and one from a query without a record index (SPV_EXT_shader_invocation_reorder rev. 3; GLSL text alike;
// D3D12's HitObject::Invoke names the same two). The flags stay in the object: hitObjectGetRayFlagsEXT returns
// them and the executed shader sees them in gl_IncomingRayFlagsEXT. The one sentence pointing the other way is
// the SPIR-V text's "the sequence OpHitObjectTraceRayEXT, OpReorderThreadWithHitObjectEXT,
// OpHitObjectExecuteShaderEXT is equivalent to OpTraceRayKHR", under which nothing would run for a hit: a
// driver that runs nothing is a CompatibilityWarning (it contradicts the execute text, but follows that
// sentence); any other outcome (another shader, a second run) is a Fail. No CTS case traces with the flag.
#include "framework/compare/expectations.h"
#include "framework/core/case.h"
#include "framework/scene/scene.h"
#include "framework/ser/row_pipelines.h"

namespace ser {
namespace {

constexpr uint32_t kFlags = kRayOpaque | kRaySkipClosestHitShader;

Result checkSkip(Session& s, std::optional<Dialect> d) {
  FeatureSet f{Feature::RayTracingPipeline};
  if (d) f.add(dialectFeature(*d));
  const std::vector<uint32_t> w = runRow(s, f, skipClosestHitPipeline(d), RowGeometry::OpaqueTriangles, {});
  Expectations e("ray"), skipped("ray");
  for (uint32_t i = 0; i < kRowRays; ++i) {
    const uint32_t* r = &w[i * kRowWords];
    if (d) e.equal(i, "state (IsHit | IsMiss << 1 | IsEmpty << 2)", rowRayHits(i) ? kStateHit : kStateMiss, r[0]);
    if (d == Dialect::Ext) e.equalHex(i, "hitObjectGetRayFlagsEXT (the trace's flags)", kFlags, r[1]);
    if (!rowRayHits(i)) {  // a miss runs its miss shader either way
      e.equalHex(i, "payload (the miss shader's marker)", kRowMissMarker, r[3]);
      if (d != Dialect::Nv) e.equalHex(i, "gl_IncomingRayFlagsEXT in the miss", kFlags, r[17]);
      continue;
    }
    if (!d) {
      e.equalHex(i, "payload (traceRayEXT skips the closest-hit: untouched)", 0, r[3]);
      e.equal(i, "closest-hit ran (its flags word)", 0, r[16]);
      continue;
    }
    if (r[3] == 0) {
      skipped.mismatch(i, "execute payload", "0: the closest-hit did not run (expected the closest-hit's marker)");
      continue;
    }
    e.equalHex(i, "execute payload (the hit group's closest-hit)", kRowHitMarker | i, r[3]);
    if (d == Dialect::Ext) e.equalHex(i, "gl_IncomingRayFlagsEXT in the executed closest-hit", kFlags, r[16]);
  }
  const Result hard = e.result();
  if (isFailure(hard.status) || skipped.ok()) return hard;
  return Result::compatibilityWarning(
      "executing a hit traced with SkipClosestHitShader ran no closest-hit: the execute text says the encoded "
      "closest-hit runs (only an empty or index-less from-query object runs nothing), the trace-reorder-execute "
      "equivalence sentence says otherwise (README, \"Readings\"):\n" +
      skipped.result().message);
}

std::vector<Case> skipClosestHitFamily() {
  std::vector<Case> cases;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    cases.push_back({{.dialect = d, .family = "skip_closest_hit", .check = "execute"},
                     {Feature::RayTracingPipeline, dialectFeature(d)}, nullptr,
                     [d] { return skipClosestHitPipeline(d).shaders(); }, [d](Session& s) { return checkSkip(s, d); }});
  cases.push_back({{.root = Root::Core, .family = "skip_closest_hit", .check = "trace"}, {Feature::RayTracingPipeline},
                   nullptr, [] { return skipClosestHitPipeline(std::nullopt).shaders(); },
                   [](Session& s) { return checkSkip(s, std::nullopt); }});
  return cases;
}

}  // namespace
SER_FAMILY(skipClosestHitFamily);
}  // namespace ser

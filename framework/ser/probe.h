// The SER hit-object probe: one pipeline per (dialect, construction, stage), shared by every scene, that
// makes a hit object for each ray, records every getter and executes it (shaders/ser_probe*.glsl).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/capture/capture.h"
#include "framework/engine/ray_program.h"
#include "framework/core/case_params.h"
#include "framework/scene/scene.h"
#include "framework/shader/module.h"
#include "framework/vk/features.h"
#include "shaders/hint_kind.h"
#include "shaders/ser_probe.h"

#include <volk.h>

namespace ser {

class Session;

// How the hit object is made.
enum class Construct {
  Trace,
  RecordMiss,
  RecordEmpty,
  RecordHit,           // NV
  RecordHitWithIndex,  // NV
  TraceSetSbtIndex,    // EXT: trace, then hitObjectSetShaderBindingTableRecordIndexEXT to another record
  FromQuery,           // EXT: hitObjectRecordFromQueryEXT(h, rayQuery, sbtRecordIndex, attributeLocation)
  FromQueryHitKind,    // EXT spec version 2: the overload with a hitKind (ignored for triangles)
};
bool isFromQuery(Construct c);
// Dialect and Stage (the stage that makes and uses it): framework/core/case_params.h.

const char* constructName(Construct c);  // "trace", "record_miss", ...
bool constructExists(Dialect d, Construct c);  // record-hit forms are NV only, set-SBT-index EXT only
Feature dialectFeature(Dialect d);
// What a probe's device needs: ray tracing pipelines, the dialect's SER, and ray queries for record-from-query.
FeatureSet probeFeatures(Dialect d, Construct c);

// A reorder between making the hit object and using it (ray generation only), or a fused form.
enum class ProbeReorder {
  None,
  Thread,          // reorderThread(h)
  ThreadHint,      // reorderThread(h, hint, bits)
  ReorderExecute,  // hitObjectReorderExecuteEXT(h, payload) instead of execute (EXT)
  ReorderExecuteHint,       // hitObjectReorderExecuteEXT(h, hint, bits, payload) (EXT)
  TraceReorderExecute,      // hitObjectTraceReorderExecuteEXT(h, ..., payload) instead of trace + execute (EXT)
  TraceReorderExecuteHint,  // ... with hint and bits (EXT)
  ExecuteThenReorder,       // execute first, then reorderThread(h), then read the getters
  Repeated,                 // reorderThread(h), reorderThread(h, hint, bits), reorderThread(hint, bits), execute
  TwoObjects,               // a second hit object (a recorded miss) live across reorderThread(h)
  BothPayloads,             // words in the trace and the execute payload live across reorderThread(h, hint, bits)
};
// Every form but None, in the order the families generate them.
inline constexpr ProbeReorder kProbeReorders[] = {
    ProbeReorder::Thread,          ProbeReorder::ThreadHint,          ProbeReorder::ReorderExecute,
    ProbeReorder::ReorderExecuteHint, ProbeReorder::TraceReorderExecute, ProbeReorder::TraceReorderExecuteHint,
    ProbeReorder::ExecuteThenReorder, ProbeReorder::Repeated,         ProbeReorder::TwoObjects,
    ProbeReorder::BothPayloads};
const char* probeReorderName(ProbeReorder r);  // "thread", "thread_hint", "reorder_execute", ...
bool probeReorderExists(Dialect d, ProbeReorder r);
bool probeReorderHasHint(ProbeReorder r);

// The hint given to a hinted reorder (shaders/hint_kind.h): the five of reorder.h plus three derived from the hit.
enum class ProbeHint : uint32_t {
  Zero = kHintZero,
  AllOnes = kHintAllOnes,
  AboveBits = kHintAboveBits,
  Uniform = kHintUniform,
  PerLane = kHintPerLane,
  InstanceId = kHintInstanceId,
  GeometryIndex = kHintGeometryIndex,
  SbtRecord = kHintSbtRecord,
};
const char* probeHintName(ProbeHint h);
// Whether the hint is taken from what the hit object hit (instance, geometry, SBT record).
bool hintFromHit(ProbeHint h);

struct ProbeKey {
  Dialect dialect;
  Construct construct;
  Stage stage;
  ProbeReorder reorder = ProbeReorder::None;
  bool otherPayload = false;  // execute with a payload of another type and location than the trace's
  std::string name() const;  // "nv.trace.raygen", "ext.trace.raygen.reorder_execute"
};

// HitObjectRecord, HitInput and the probe's protocol words: shaders/ser_probe.h.
static_assert(sizeof(HitObjectRecord) == 240);
static_assert(sizeof(HitInput) == 48);

struct ProbeResult {
  std::vector<HitObjectRecord> probes;
  std::vector<CaptureRecord> executions;
};

// The probe pipeline's own modules (raygen, miss, the two closest-hits).
std::vector<ShaderModule> probeShaders(const ProbeKey& key);
// Every module its pipeline compiles: those and the scene hit groups' (what a probe case declares).
std::vector<ShaderModule> probePipelineModules(const ProbeKey& key);
// Every probe pipeline of both dialects (each construct and stage, reorder form, other-payload execute): what
// the compile tests and the layer's lowering tests go through.
std::vector<ProbeKey> allProbeKeys();
uint32_t probeRecursionDepth(const ProbeKey& key);

// Runs the probe over every ray of `scene` (record-hit inputs from `inputs`, one per ray). The dispatch is
// cached in the session, so every case of one (key, scene) batch shares one run.
ProbeResult runProbe(Session& session, const ProbeKey& key, const Scene& scene,
                            const std::vector<HitInput>& inputs, ProbeHint hint = ProbeHint::Zero,
                            uint32_t bits = 0);

}  // namespace ser

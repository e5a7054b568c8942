#include "framework/ser/probe.h"

#include "framework/capture/scene_program.h"
#include "framework/engine/ray_dispatch.h"
#include "framework/ser/expectation.h"

namespace ser {

const char* constructName(Construct c) {
  switch (c) {
    case Construct::Trace: return "trace";
    case Construct::RecordMiss: return "record_miss";
    case Construct::RecordEmpty: return "record_empty";
    case Construct::RecordHit: return "record_hit";
    case Construct::RecordHitWithIndex: return "record_hit_with_index";
    case Construct::TraceSetSbtIndex: return "set_sbt_record_index";
    case Construct::FromQuery: return "record_from_query";
    case Construct::FromQueryHitKind: return "record_from_query_hit_kind";
  }
  return "?";
}

bool constructExists(Dialect d, Construct c) {
  // hitObjectRecordHitNV and hitObjectRecordHitWithIndexNV have no EXT form (the EXT records hits from
  // ray queries instead).
  // hitObjectSetShaderBindingTableRecordIndex is EXT only.
  if (c == Construct::TraceSetSbtIndex || isFromQuery(c)) return d == Dialect::Ext;
  return d == Dialect::Nv || (c != Construct::RecordHit && c != Construct::RecordHitWithIndex);
}

Feature dialectFeature(Dialect d) { return d == Dialect::Ext ? Feature::SerExt : Feature::SerNv; }

bool isFromQuery(Construct c) { return c == Construct::FromQuery || c == Construct::FromQueryHitKind; }

FeatureSet probeFeatures(Dialect d, Construct c) {
  FeatureSet f{Feature::RayTracingPipeline, dialectFeature(d)};
  if (isFromQuery(c)) f.add(Feature::RayQuery);
  return f;
}

const char* probeReorderName(ProbeReorder r) {
  switch (r) {
    case ProbeReorder::None: return "none";
    case ProbeReorder::Thread: return "thread";
    case ProbeReorder::ThreadHint: return "thread_hint";
    case ProbeReorder::ReorderExecute: return "reorder_execute";
    case ProbeReorder::ReorderExecuteHint: return "reorder_execute_hint";
    case ProbeReorder::TraceReorderExecute: return "trace_reorder_execute";
    case ProbeReorder::TraceReorderExecuteHint: return "trace_reorder_execute_hint";
    case ProbeReorder::ExecuteThenReorder: return "execute_then_reorder";
    case ProbeReorder::Repeated: return "repeated";
    case ProbeReorder::TwoObjects: return "two_hit_objects";
    case ProbeReorder::BothPayloads: return "both_payloads";
  }
  return "?";
}

bool probeReorderExists(Dialect d, ProbeReorder r) {
  // The fused forms are EXT only.
  return d == Dialect::Ext || r == ProbeReorder::None || r == ProbeReorder::Thread || r == ProbeReorder::ThreadHint ||
         r == ProbeReorder::ExecuteThenReorder || r == ProbeReorder::Repeated || r == ProbeReorder::TwoObjects ||
         r == ProbeReorder::BothPayloads;
}

bool probeReorderHasHint(ProbeReorder r) {
  return r == ProbeReorder::ThreadHint || r == ProbeReorder::ReorderExecuteHint ||
         r == ProbeReorder::TraceReorderExecuteHint;
}

bool hintFromHit(ProbeHint h) {
  return h == ProbeHint::InstanceId || h == ProbeHint::GeometryIndex || h == ProbeHint::SbtRecord;
}

const char* probeHintName(ProbeHint h) {
  switch (h) {
    case ProbeHint::Zero: return "zero";
    case ProbeHint::AllOnes: return "all_ones";
    case ProbeHint::AboveBits: return "above_bits";
    case ProbeHint::Uniform: return "uniform";
    case ProbeHint::PerLane: return "per_lane";
    case ProbeHint::InstanceId: return "instance_id";
    case ProbeHint::GeometryIndex: return "geometry_index";
    case ProbeHint::SbtRecord: return "sbt_record";
  }
  return "?";
}

std::string ProbeKey::name() const {
  std::string n = std::string(dialectName(dialect)) + "." + constructName(construct) + "." + stageName(stage);
  if (reorder != ProbeReorder::None) n += std::string(".") + probeReorderName(reorder);
  if (otherPayload) n += ".other_payload";
  return n;
}

namespace {

// The GLSL that makes hit object `h` for ray `r` (ser_probe.glsl's ${CONSTRUCT}). The trace payload is
// location 3; record-hit takes its values from hitInputs[i] and the attributes from the attribute variables.
std::string constructCode(Construct c) {
  switch (c) {
    case Construct::Trace:
      return "hoTraceRay(h, tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, "
             "r.direction, r.tMax, 3);";
    case Construct::TraceSetSbtIndex:
      // hitInputs[i] holds another record of the same intersection type for certain hits (see
      // recordHitInputs); executing must then run that record's shader.
      return "hoTraceRay(h, tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, "
             "r.direction, r.tMax, 3);\n  if (hit.valid != 0u) hoSetSbtRecordIndex(h, hit.sbtRecordIndex);";
    case Construct::FromQuery:
    case Construct::FromQueryHitKind: {
      // Every triangle candidate is confirmed, which is what a trace with accepting (or no) any-hit
      // shaders commits; the family only uses scenes where that holds. The SBT record index is passed in
      // (hitInputs[i]); the hitKind overload's 0x12 must be ignored for triangles (kind from the query).
      const std::string record = c == Construct::FromQuery ? "hoRecordFromQuery(h, q, hit.sbtRecordIndex, 0);"
                                                           : "hoRecordFromQuery(h, q, hit.sbtRecordIndex, 0, 0x12u);";
      return "rayQueryEXT q;\n"
             "  rayQueryInitializeEXT(q, tlas, r.flags, r.cullMask, r.origin, r.tMin, r.direction, r.tMax);\n"
             "  while (rayQueryProceedEXT(q))\n"
             "    if (rayQueryGetIntersectionTypeEXT(q, false) == gl_RayQueryCandidateIntersectionTriangleEXT)\n"
             "      rayQueryConfirmIntersectionEXT(q);\n"
             "  " + record;
    }
    case Construct::RecordMiss:
      return "hoRecordMiss(h, r.flags, r.missIndex & 0xFFFFu, r.origin, r.tMin, r.direction, r.tMax);";
    case Construct::RecordEmpty: return "hoRecordEmpty(h);";
    case Construct::RecordHit:
    case Construct::RecordHitWithIndex: {
      // Record-hit gets the low 4 bits of the ray's SBT offset and stride: traceRayEXT must ignore the bits
      // above (the trace families check that), but whether record-hit must is not written down, and the
      // unmasked values (sbt_indexing: 0x12/0x21, 0xF3/0x30) hung the H100 in closest-hit (README, issues).
      const std::string sbt = c == Construct::RecordHit ? "r.sbtOffset & 0xFu, r.sbtStride & 0xFu" : "hit.sbtRecordIndex";
      const std::string fn = c == Construct::RecordHit ? "hoRecordHit" : "hoRecordHitWithIndex";
      const std::string args = "(h, tlas, hit.instanceId, hit.primitiveId, hit.geometryIndex, hit.hitKind, " + sbt +
                               ", r.origin, r.tMin, r.direction, hit.t, ";
      return "if (hit.valid != 0u) {\n"
             "    if (isTriangleKind(hit.hitKind)) {\n"
             "      triangleAttributes = hit.attributes.xy;\n"
             "      " + fn + args + "0);\n"
             "    } else {\n"
             "      sphereAttributes = hit.attributes.xyz;\n"
             "      " + fn + args + "1);\n"
             "    }\n"
             "  }";
    }
  }
  return "";
}

}  // namespace

uint32_t pcgHash(uint32_t v) {
  const uint32_t s = v * 747796405u + 2891336453u;
  const uint32_t w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
  return (w >> 22u) ^ w;
}

uint32_t probeRecursionDepth(const ProbeKey& key) {
  // raygen probe: its trace and execute are depth 1. Closest-hit / miss probe: under the primary trace.
  return key.stage == Stage::Raygen ? 1 : 2;
}

// The ${REORDER} and ${EXECUTE} points of ser_probe.glsl, and the construction the fused trace replaces.
void reorderCode(ProbeReorder r, std::string& construct, std::string& reorder, std::string& execute) {
  const std::string traceArgs =
      "h, tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, r.direction, r.tMax";
  reorder = "";
  execute = "hoExecute(h, EXEC_LOCATION);";
  switch (r) {
    case ProbeReorder::None: break;
    case ProbeReorder::Thread: reorder = "reorderThread(h);"; break;
    case ProbeReorder::ThreadHint: reorder = "reorderThread(h, hintFor(i, h), reorderBits);"; break;
    // The object must outlive its own execution and a reorder after it.
    case ProbeReorder::ExecuteThenReorder:
      reorder = "hoExecute(h, EXEC_LOCATION);\n  reorderThread(h);";
      execute = "";
      break;
    // A second object, a miss recorded with the ray's miss index, must come through the reorder of the
    // first unchanged (its state and SBT record are read after it, next to the first object's getters).
    case ProbeReorder::TwoObjects:
      reorder = "HitObject h2;\n  hoRecordMiss(h2, r.flags, r.missIndex & 0xFFFFu, r.origin, r.tMin, r.direction, r.tMax);\n"
                "  reorderThread(h);";
      execute = "probes[i].secondState = (hoIsHit(h2) ? 1u : 0u) | (hoIsMiss(h2) ? 2u : 0u) | (hoIsEmpty(h2) ? 4u : 0u);\n"
                "  probes[i].secondSbtIndex = hoGetSbtRecordIndex(h2);\n  hoExecute(h, EXEC_LOCATION);";
      break;
    // Words in both payloads (the trace's at location 3, the execute's) must come through a hinted reorder;
    // the execute payload's words are then cleared, so that its check after the execute is the usual one.
    case ProbeReorder::BothPayloads:
      reorder = "tracePayload.marker = 0x7AC00000u | (i & 0xFFFFu);\n  tracePayload.tail = pcgHash(i);\n"
                "  executePayload.marker = 0xE8EC0000u | (i & 0xFFFFu);\n  executePayload.tail = pcgHash(i ^ 0x9E3779B9u);\n"
                "  reorderThread(h, hintFor(i, h), reorderBits);\n"
                "  const uvec4 live = uvec4(tracePayload.marker, tracePayload.tail, executePayload.marker, executePayload.tail);\n"
                "  executePayload.marker = 0u;\n  executePayload.tail = 0u;";
      execute = "probes[i].livePayloads = live;\n  hoExecute(h, EXEC_LOCATION);";
      break;
    case ProbeReorder::Repeated:
      reorder = "reorderThread(h);\n  reorderThread(h, hintFor(i, h), reorderBits);\n"
                "  reorderThread(hintFor(i, h), reorderBits);";
      break;
    case ProbeReorder::ReorderExecute: execute = "hoReorderExecute(h, EXEC_LOCATION);"; break;
    case ProbeReorder::ReorderExecuteHint: execute = "hoReorderExecute(h, hintFor(i, h), reorderBits, EXEC_LOCATION);"; break;
    // The fused trace traces, reorders and executes at once; the getters are read from h afterwards.
    case ProbeReorder::TraceReorderExecute:
      construct = "hoTraceReorderExecute(" + traceArgs + ", EXEC_LOCATION);";
      execute = "";
      break;
    case ProbeReorder::TraceReorderExecuteHint:
      construct = "hoTraceReorderExecute(" + traceArgs + ", hintFor(i, h), reorderBits, EXEC_LOCATION);";
      execute = "";
      break;
  }
}

std::vector<ProbeKey> allProbeKeys() {
  std::vector<ProbeKey> keys;
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (Construct c : {Construct::Trace, Construct::RecordMiss, Construct::RecordEmpty, Construct::RecordHit,
                        Construct::RecordHitWithIndex, Construct::TraceSetSbtIndex, Construct::FromQuery,
                        Construct::FromQueryHitKind})
      for (Stage s : {Stage::Raygen, Stage::ClosestHit, Stage::Miss})
        if (constructExists(d, c)) keys.push_back({d, c, s});
  // Reorders and the fused forms: ray generation only, on traced objects.
  for (Dialect d : {Dialect::Ext, Dialect::Nv})
    for (ProbeReorder r : kProbeReorders)
      if (probeReorderExists(d, r)) keys.push_back({d, Construct::Trace, Stage::Raygen, r});
  // Execute with a payload of another type and location.
  for (Dialect d : {Dialect::Ext, Dialect::Nv}) keys.push_back({d, Construct::Trace, Stage::Raygen, ProbeReorder::None, true});
  return keys;
}

std::vector<ShaderModule> probeShaders(const ProbeKey& key) {
  std::string construct = constructCode(key.construct), reorder, execute;
  reorderCode(key.reorder, construct, reorder, execute);
  Substitutions common = {{"DIALECT", key.dialect == Dialect::Ext ? "EXT" : "NV"},
                          {"CONSTRUCT", construct},
                          {"REORDER", reorder},
                          {"EXEC_PAYLOAD", key.otherPayload ? "WidePayload" : "ProbePayload"},
                          {"EXEC_LOCATION", key.otherPayload ? "4" : "2"},
                          {"PROBE_EXTENSIONS", isFromQuery(key.construct) ? "#extension GL_EXT_ray_query : require" : ""},
                          {"EXECUTE", execute},
                          // What the construction can make: the getters and executed shaders of the others
                          // are compiled out (dead code would only add mutants no case can kill).
                          {"PROBE_HITS", constructMakes(key, ObjectKind::Hit) ? "1" : "0"},
                          {"PROBE_MISSES", constructMakes(key, ObjectKind::Miss) ? "1" : "0"},
                          // The probe in the module's name (mutant ids, equivalence rules): "nv.trace.miss".
                          {"PROBE_KEY", key.name()}};
  auto with = [&](const char* point, bool on) {
    Substitutions s = common;
    s[point] = on ? "1" : "0";
    return s;
  };
  return {
      {VK_SHADER_STAGE_RAYGEN_BIT_KHR, "ser_probe.rgen", with("PROBE_IN_RAYGEN", key.stage == Stage::Raygen)},
      {VK_SHADER_STAGE_MISS_BIT_KHR, "ser_probe.rmiss", with("PROBE_IN_MISS", key.stage == Stage::Miss)},
      {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "ser_probe_triangle.rchit",
       with("PROBE_IN_CLOSEST_HIT", key.stage == Stage::ClosestHit)},
      {VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, "ser_probe_sphere.rchit",
       with("PROBE_IN_CLOSEST_HIT", key.stage == Stage::ClosestHit)},
  };
}

namespace {

RayProgram probeProgram(const ProbeKey& key) {
  const auto shaders = probeShaders(key);
  RayProgram p;
  p.recursionDepth = probeRecursionDepth(key);
  p.raygen = shaders[0];
  p.miss = {shaders[1]};
  p.sceneHitGroups = SceneHitGroups{shaders[2], shaders[3]};
  return p;
}

}  // namespace

std::vector<ShaderModule> probePipelineModules(const ProbeKey& key) { return probeProgram(key).shaders(); }

ProbeResult runProbe(Session& session, const ProbeKey& key, const Scene& scene, const std::vector<HitInput>& inputs,
                     ProbeHint hint, uint32_t bits) {
  // Bindings: those of every scene program (0 TLAS, 1 rays, 3 box table, 4 boxes), 2 executions, 5 probes,
  // 6 hit inputs, 7 reorder control (bits, hint kind).
  RayDispatch d;
  d.features = probeFeatures(key.dialect, key.construct);
  d.program = probeProgram(key);
  d.scene = &scene;
  const size_t n = scene.rays.size();
  const uint32_t control[2] = {bits, static_cast<uint32_t>(hint)};
  d.buffers = sceneInputs(scene);
  d.buffers.insert(d.buffers.end(), {BufferSpec::output(2, sizeof(CaptureRecord) * n), BufferSpec::output(5, sizeof(HitObjectRecord) * n),
                                     BufferSpec::input(6, inputs), BufferSpec::input(7, std::span<const uint32_t>(control))});
  d.sbt = sceneSbtFor(d.program, scene);
  d.launch.width = static_cast<uint32_t>(n);
  const DispatchOutputs& out = dispatch(session, d);
  return {out.read<HitObjectRecord>(5, n), out.read<CaptureRecord>(2, n)};
}

}  // namespace ser

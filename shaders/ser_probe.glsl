// The hit-object probe shared by every stage of the SER probe pipeline: make a hit object for ray i as the
// construction code (CONSTRUCT point below) says, write everything its getters return (HitObjectRecord, mirrored in
// framework/ser/probe.h), then execute it; the executed closest-hit or miss writes a CaptureRecord.
//
// Bindings: 0 TLAS, 1 rays, 2 execution records, 3-4 sphere boxes (intersection_sphere.rint),
// 5 hit-object records, 6 hit inputs (what record-hit encodes), 7 reorder control.
//
// PROBE_HITS and PROBE_MISSES say whether the construction can make a hit and a miss (constructMakes): the
// getters only such objects define, and the executed shader that only they reach, are compiled out
// otherwise, since no case could see them.
//
// The including shader defines PROBE_HERE to 1 in the one stage that probes. The others see only the
// records: they use no SER at all (and glslang 16.6 emits an unused hitObjectAttribute variable without
// the SER capability, which spirv-val rightly rejects).
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#include "ray_input.glsl"
#include "capture.glsl"
#if PROBE_HERE
${PROBE_EXTENSIONS}
#include "ser_dialect.glsl"
#endif

struct HitObjectRecord {
  uint probed;        // 1 once the probe ran for this ray
  uint state;         // bit 0 IsHit, bit 1 IsMiss, bit 2 IsEmpty
  uint instanceId;
  uint instanceCustomIndex;
  uint geometryIndex;
  uint primitiveIndex;
  uint hitKind;
  uint sbtRecordIndex;
  uint rayFlags;
  uint shaderRecordId;  // first word of the SBT record, read through the shader record buffer handle
  float tMin;
  float tMax;
  vec3 worldOrigin;
  vec3 worldDirection;
  vec3 objectOrigin;
  vec3 objectDirection;
  mat4x3 objectToWorld;
  mat4x3 worldToObject;
  vec4 attributes;
  uint payloadMarker;  // the execute payload's marker and tail after the execute
  uint payloadTail;
  uint secondState;     // a second hit object kept live across the reorder (ProbeReorder::TwoObjects)
  uint secondSbtIndex;
  uvec4 livePayloads;   // trace and execute payload words kept live across a reorder (ProbeReorder::BothPayloads)
};

// What record-hit encodes for a ray: the reference model's hit.
struct HitInput {
  int instanceId;
  int primitiveId;
  int geometryIndex;
  uint hitKind;
  uint sbtRecordIndex;
  uint valid;
  float t;
  float pad;
  vec4 attributes;
};

struct ProbePayload {
  uint mode;    // PROBE: the shader receiving it runs the probe; CAPTURE: it records the execution
  uint marker;  // written by the executed shader: 0xC0DE0000 | its record id
  uint tail;    // written by the executed shader: 0x7A110000 | its record id
};
// A payload of another type and size, for executing with a payload unlike the trace's (same fields, other
// offsets, so a driver that mixes the two up writes the wrong words).
struct WidePayload {
  uint mode;
  vec4 filler;
  uint marker;
  uvec3 pad;
  uint tail;
};
// The execute payload's type and location (framework/ser/probe.cpp: ProbeKey::otherPayload).
#define ExecPayload ${EXEC_PAYLOAD}
#define EXEC_LOCATION ${EXEC_LOCATION}
// Probe ${PROBE_KEY}.
#define PROBE_HITS ${PROBE_HITS}
#define PROBE_MISSES ${PROBE_MISSES}
// The tail the executed shader leaves: set once; a second execution of one object (a driver running an
// execute twice) leaves 0xD0D0D0D0 instead, which no check accepts.
uint executedTail(uint before, uint recordId) { return before == 0u ? 0x7A110000u | recordId : 0xD0D0D0D0u; }
const uint PROBE = 1u;
const uint CAPTURE = 2u;

layout(set = 0, binding = 0) uniform accelerationStructureEXT tlas;
layout(set = 0, binding = 1, scalar) readonly buffer Rays { RayInput rays[]; };
layout(set = 0, binding = 2, scalar) buffer Executions { CaptureRecord executions[]; };
layout(set = 0, binding = 5, scalar) buffer Probes { HitObjectRecord probes[]; };
layout(set = 0, binding = 6, scalar) readonly buffer HitInputs { HitInput hitInputs[]; };
layout(set = 0, binding = 7, scalar) readonly buffer ProbeControl {
  uint reorderBits;  // the hint bit count of a hinted reorder
  uint hintKind;     // ProbeHint (framework/ser/probe.h)
};
layout(buffer_reference, std430) readonly buffer ShaderRecordRef { uint id; };

#if PROBE_HERE
layout(location = 0) hitObjectAttribute vec2 triangleAttributes;
layout(location = 1) hitObjectAttribute vec3 sphereAttributes;

bool isTriangleKind(uint kind) { return kind == 0xFEu || kind == 0xFFu; }
// Whether h is a hit or a miss, asking only about the kinds the construction can make.
#if PROBE_HITS && PROBE_MISSES
#define HIT_OR_MISS(h) (hoIsHit(h) || hoIsMiss(h))
#elif PROBE_HITS
#define HIT_OR_MISS(h) hoIsHit(h)
#else
#define HIT_OR_MISS(h) hoIsMiss(h)
#endif

void recordGetters(uint i, HitObject h) {
  HitObjectRecord p;
  p.probed = 1u;
  p.state = (hoIsHit(h) ? 1u : 0u) | (hoIsMiss(h) ? 2u : 0u) | (hoIsEmpty(h) ? 4u : 0u);
  p.instanceId = 0u; p.instanceCustomIndex = 0u; p.geometryIndex = 0u; p.primitiveIndex = 0u; p.hitKind = 0u;
  p.sbtRecordIndex = 0u; p.rayFlags = 0u; p.shaderRecordId = 0u; p.tMin = 0.0; p.tMax = 0.0;
  p.secondState = 0u; p.secondSbtIndex = 0u; p.livePayloads = uvec4(0u);
  p.worldOrigin = vec3(0.0); p.worldDirection = vec3(0.0); p.objectOrigin = vec3(0.0); p.objectDirection = vec3(0.0);
  p.objectToWorld = mat4x3(0.0); p.worldToObject = mat4x3(0.0); p.attributes = vec4(0.0);
  // Getters are only defined for what was encoded: nothing for an empty object, ray values and the SBT
  // record for a miss, everything for a hit.
#if PROBE_HITS || PROBE_MISSES
  if (HIT_OR_MISS(h)) {
    p.tMin = hoGetRayTMin(h);
    p.tMax = hoGetRayTMax(h);
    p.worldOrigin = hoGetWorldRayOrigin(h);
    p.worldDirection = hoGetWorldRayDirection(h);
    p.sbtRecordIndex = hoGetSbtRecordIndex(h);
    p.shaderRecordId = ShaderRecordRef(hoGetShaderRecordBufferHandle(h)).id;
#if defined(SER_EXT)
    p.rayFlags = hoGetRayFlags(h);
#endif
  }
#endif
#if PROBE_HITS
  if (hoIsHit(h)) {
    p.instanceId = uint(hoGetInstanceId(h));
    p.instanceCustomIndex = uint(hoGetInstanceCustomIndex(h));
    p.geometryIndex = uint(hoGetGeometryIndex(h));
    p.primitiveIndex = uint(hoGetPrimitiveIndex(h));
    p.hitKind = hoGetHitKind(h);
    p.objectOrigin = hoGetObjectRayOrigin(h);
    p.objectDirection = hoGetObjectRayDirection(h);
    p.objectToWorld = hoGetObjectToWorld(h);
    p.worldToObject = hoGetWorldToObject(h);
    if (isTriangleKind(p.hitKind)) {
      hoGetAttributes(h, 0);
      p.attributes = vec4(triangleAttributes, 0.0, 0.0);
    } else {
      hoGetAttributes(h, 1);
      p.attributes = vec4(sphereAttributes, 0.0);
    }
  }
#endif
  probes[i] = p;
}

#include "pcg_hash.glsl"

// The coherence hint of a hinted reorder (ProbeHint): fixed patterns, or what the hit object hit.
uint hintFor(uint i, HitObject h) {
  switch (hintKind) {
    case 0u: return 0u;
    case 1u: return 0xFFFFFFFFu;
    case 2u: return reorderBits >= 32u ? 0u : (0xFFFFFFFFu << reorderBits);
    case 3u: return 0x5A5A5A5Au;
    case 4u: return pcgHash(i);
    case 5u: return hoIsHit(h) ? uint(hoGetInstanceId(h)) : 0xFFu;
    case 6u: return hoIsHit(h) ? uint(hoGetGeometryIndex(h)) : 0xFFu;
    default: return hoIsHit(h) || hoIsMiss(h) ? hoGetSbtRecordIndex(h) : 0xFFu;
  }
}

// Makes the hit object for ray i, optionally reorders, records its getters and executes it with a payload
// that tells the executed shader to capture.
layout(location = EXEC_LOCATION) rayPayloadEXT ExecPayload executePayload;
layout(location = 3) rayPayloadEXT ProbePayload tracePayload;

void probeRay(uint i) {
  const RayInput r = rays[i];
  const HitInput hit = hitInputs[i];
  HitObject h;
  hoRecordEmpty(h);
  executePayload.mode = CAPTURE;
  executePayload.marker = 0u;
  executePayload.tail = 0u;
  ${CONSTRUCT}
  ${REORDER}
  recordGetters(i, h);
  ${EXECUTE}
  // What the executed shader left in the payload (nothing for an empty object).
  probes[i].payloadMarker = executePayload.marker;
  probes[i].payloadTail = executePayload.tail;
}
#endif  // PROBE_HERE

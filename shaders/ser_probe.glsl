// The hit-object probe shared by every stage of the SER probe pipeline: make a hit object for ray i as
// CONSTRUCT says (ser_probe_ray.glsl), write everything its getters return (HitObjectRecord, ser_probe.h),
// then execute it; the executed closest-hit or miss writes a CaptureRecord (capture.h).
//
// Bindings: 0 TLAS, 1 rays, 2 execution records, 3-4 sphere boxes (intersection_sphere.rint),
// 5 hit-object records, 6 hit inputs (what record-hit encodes), 7 reorder control.
//
// PROBE_HITS and PROBE_MISSES say whether the construction can make a hit and a miss (constructMakes): the
// getters only such objects define, and the executed shader that only they reach, are compiled out
// otherwise, since no case could see them.
//
// The including shader defines PROBE_HERE to 1 in the one stage that probes. The others see only the
// records: they use no SER at all (glslang emits an unused hitObjectAttribute variable without the SER
// capability, which spirv-val rejects: README, "Driver and compiler issues found").
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#include "ray_input.glsl"
#include "capture.h"
#include "ser_probe.h"
#include "hint_kind.h"
// The probe's variant (framework/ser/probe.cpp, ProbeKey): how the object is made, reordered and executed.
#define CONSTRUCT_${CONSTRUCT}
#define REORDER_${REORDER}
#if PROBE_HERE
#if defined(CONSTRUCT_record_from_query) || defined(CONSTRUCT_record_from_query_hit_kind)
#extension GL_EXT_ray_query : require
#endif
#include "ser_dialect.glsl"
#endif

struct ProbePayload {
  uint mode;    // PROBE: the shader receiving it runs the probe; CAPTURE: it records the execution
  uint marker;  // written by the executed shader: kPayloadMarker | its record id
  uint tail;    // written by the executed shader: kPayloadTail | its record id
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
// The execute payload's type and location (ProbeKey::otherPayload).
#if ${OTHER_PAYLOAD}
#define ExecPayload WidePayload
#define EXEC_LOCATION 4
#else
#define ExecPayload ProbePayload
#define EXEC_LOCATION 2
#endif
// Probe ${PROBE_KEY}.
#define PROBE_HITS ${PROBE_HITS}
#define PROBE_MISSES ${PROBE_MISSES}
// The tail the executed shader leaves: set once; a second execution of one object leaves kPayloadTailTwice.
uint executedTail(uint before, uint recordId) { return before == 0u ? kPayloadTail | recordId : kPayloadTailTwice; }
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
  p.state = (hoIsHit(h) ? kStateHit : 0u) | (hoIsMiss(h) ? kStateMiss : 0u) | (hoIsEmpty(h) ? kStateEmpty : 0u);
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

// The coherence hint of a hinted reorder (hint_kind.h): fixed patterns, or what the hit object hit.
uint hintFor(uint i, HitObject h) {
  switch (hintKind) {
    case kHintZero: return 0u;
    case kHintAllOnes: return 0xFFFFFFFFu;
    case kHintAboveBits: return reorderBits >= 32u ? 0u : (0xFFFFFFFFu << reorderBits);
    case kHintUniform: return 0x5A5A5A5Au;
    case kHintPerLane: return pcgHash(i);
    case kHintInstanceId: return hoIsHit(h) ? uint(hoGetInstanceId(h)) : 0xFFu;
    case kHintGeometryIndex: return hoIsHit(h) ? uint(hoGetGeometryIndex(h)) : 0xFFu;
    default: return hoIsHit(h) || hoIsMiss(h) ? hoGetSbtRecordIndex(h) : 0xFFu;  // kHintSbtRecord
  }
}

layout(location = EXEC_LOCATION) rayPayloadEXT ExecPayload executePayload;
layout(location = 3) rayPayloadEXT ProbePayload tracePayload;

#include "ser_probe_ray.glsl"
#endif  // PROBE_HERE

// The SER probe's records and protocol words (scalar layout), shared by shaders/ser_probe*.glsl and
// framework/ser/probe.h: what the probe writes per ray, what record-hit encodes, and the words the
// executed shaders and the live-payload reorder leave.
#ifndef SER_PROBE_H
#define SER_PROBE_H
#include "cpp_glsl.h"
#include "pcg_hash.h"
SER_SHARED_BEGIN

// HitObjectRecord::state and secondState: hitObjectIsHit, IsMiss, IsEmpty.
SER_CONST uint kStateHit = 1u, kStateMiss = 2u, kStateEmpty = 4u;
// What the executed shader leaves in the execute payload: marker and tail, each with its record id.
SER_CONST uint kPayloadMarker = 0xC0DE0000u, kPayloadTail = 0x7A110000u;
// The tail a second execution of one object leaves instead (a driver running an execute twice): no check
// accepts it.
SER_CONST uint kPayloadTailTwice = 0xD0D0D0D0u;

struct HitObjectRecord {
  uint probed;        // 1 once the probe ran for this ray
  uint state;         // kStateHit | kStateMiss | kStateEmpty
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
  uint payloadMarker;   // the execute payload's marker and tail after the execute
  uint payloadTail;
  uint secondState;     // ProbeReorder::TwoObjects: the second object's state bits and SBT record
  uint secondSbtIndex;
  uvec4 livePayloads;   // ProbeReorder::BothPayloads: trace marker, trace tail, execute marker, execute tail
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

// ProbeReorder::BothPayloads: word k of livePayloads for ray i, what the probe puts in the trace payload
// (k 0, 1) and the execute payload (k 2, 3) before the reorder.
SER_FN uint livePayloadWord(uint i, uint k) {
  switch (k) {
    case 0u: return 0x7AC00000u | (i & 0xFFFFu);
    case 1u: return pcgHash(i);
    case 2u: return 0xE8EC0000u | (i & 0xFFFFu);
    default: return pcgHash(i ^ 0x9E3779B9u);
  }
}

SER_SHARED_END
#endif  // SER_PROBE_H

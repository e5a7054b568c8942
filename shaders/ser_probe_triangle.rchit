#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#define SER_${DIALECT}
#define PROBE_HERE ${PROBE_IN_CLOSEST_HIT}
#include "ser_probe.glsl"
#include "capture_builtins.glsl"

layout(location = 0) rayPayloadInEXT ExecPayload payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };
hitAttributeEXT vec2 attribs;

// Reached by the primary trace (mode PROBE, stage closest-hit): probe. Reached by an execute (mode CAPTURE):
// record what the executed shader sees.
void main() {
  const uint i = gl_LaunchIDEXT.x;
  if (payload.mode == PROBE) {
#if PROBE_HERE
    probeRay(i);
#endif
  }
#if PROBE_HITS  // only an executed hit reaches this shader in capture mode
  else {
    executions[i] = capturedHit(recordId, vec4(attribs, 0.0, 0.0));
    payload.marker = kPayloadMarker | recordId;
    payload.tail = executedTail(payload.tail, recordId);
  }
#endif
}

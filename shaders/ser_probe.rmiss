#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#define SER_${DIALECT}
#define PROBE_HERE ${PROBE_IN_MISS}
#define CAPTURE_MISS
#include "ser_probe.glsl"
#include "capture_builtins.glsl"

layout(location = 0) rayPayloadInEXT ExecPayload payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };

void main() {
  const uint i = gl_LaunchIDEXT.x;
  if (payload.mode == PROBE) {
#if PROBE_HERE
    probeRay(i);
#endif
  }
#if PROBE_MISSES  // only an executed miss reaches this shader in capture mode
  else {
    executions[i] = capturedMiss(recordId);
    payload.marker = kPayloadMarker | recordId;
    payload.tail = executedTail(payload.tail, recordId);
  }
#endif
}

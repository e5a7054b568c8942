#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#include "ser_trace_payload.glsl"
// core.trace_payload: the closest-hit marks the payload's `pad` with its primitive.
layout(location = 0) rayPayloadInEXT TracePayload tracePayload;

void main() { tracePayload.pad = 0xC0DE0000u | uint(gl_PrimitiveID); }

#version 460
#extension GL_EXT_ray_tracing : require
// The row pipelines' second closest-hit (hit record 1), reached only by executing a hit object whose record is
// 1: it marks the execute payload with its own marker.
layout(location = 1) rayPayloadInEXT uint executePayload;

// Set once: a second execution of the object leaves 0xD0D0D0D0.
void main() { executePayload = executePayload == 0u ? 0xC1DE0000u | uint(gl_PrimitiveID) : 0xD0D0D0D0u; }

#version 460
#extension GL_EXT_ray_tracing : require
// The row pipelines' miss shader, reached only by executing a miss object: it marks the execute payload.
layout(location = 1) rayPayloadInEXT uint executePayload;

// Set once: a second execution of the object leaves 0xD0D0D0D0.
void main() { executePayload = executePayload == 0u ? 0x3155u : 0xD0D0D0D0u; }

#version 460
#extension GL_EXT_ray_tracing : require
// The row pipelines' miss shader, reached only by executing a miss object: it marks the execute payload.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() { executePayload = 0x3155u; }

#version 460
#extension GL_EXT_ray_tracing : require
// The row pipelines' closest-hit where only which shader ran matters: it marks the execute payload.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() { executePayload = 0xC0DE0000u | uint(gl_PrimitiveID); }

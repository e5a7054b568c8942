#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_row.glsl"
// The skip-closest-hit pipelines' closest-hit: the flags it sees (word 16) and its marker.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  words[gl_LaunchIDEXT.x * kRowWords + 16u] = gl_IncomingRayFlagsEXT;
  executePayload = executePayload == 0u ? 0xC0DE0000u | uint(gl_PrimitiveID) : 0xD0D0D0D0u;  // 2nd run: wrong
}

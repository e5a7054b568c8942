#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#extension GL_NV_ray_tracing_motion_blur : require
#include "ser_row.glsl"
// The motion pipelines' closest-hit: the time it sees (word 16) and its marker.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  words[gl_LaunchIDEXT.x * kRowWords + 16u] = floatBitsToUint(gl_CurrentRayTimeNV);
  executePayload = executePayload == 0u ? 0xC0DE0000u | uint(gl_PrimitiveID) : 0xD0D0D0D0u;  // 2nd run: wrong
}

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#extension GL_NV_ray_tracing_motion_blur : require
#include "ser_row.glsl"
// The motion pipelines' miss shaders (MARKER: 0x3155 for miss record 0, 0x3255 for record 1): the time they see
// (word 17) and their marker.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  words[gl_LaunchIDEXT.x * kRowWords + 17u] = floatBitsToUint(gl_CurrentRayTimeNV);
  executePayload = executePayload == 0u ? ${MARKER}u : 0xD0D0D0D0u;  // 2nd run: wrong
}

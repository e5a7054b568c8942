#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_row.glsl"
// The skip-closest-hit pipelines' miss: the flags it sees (word 17) and its marker.
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  words[gl_LaunchIDEXT.x * kRowWords + 17u] = gl_IncomingRayFlagsEXT;
  executePayload = executePayload == 0u ? 0x3155u : 0xD0D0D0D0u;  // 2nd run: wrong
}

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_ray_tracing_position_fetch : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_row.glsl"
// The hit triangle's vertices as the closest-hit reads them (words 16..24).
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  const uint o = gl_LaunchIDEXT.x * kRowWords;
  for (uint v = 0u; v < 3u; ++v)
    for (uint c = 0u; c < 3u; ++c) words[o + 16u + 3u * v + c] = floatBitsToUint(gl_HitTriangleVertexPositionsEXT[v][c]);
  executePayload = executePayload == 0u ? 0xC0DE0000u | uint(gl_PrimitiveID) : 0xD0D0D0D0u;  // 2nd run: wrong
}

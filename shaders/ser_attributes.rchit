#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_row.glsl"
// Reached by executing the hit object: the attributes as the executed shader receives them (words 16..).
${ATTR_DECL}
hitAttributeEXT ${ATTR_VAR};
layout(location = 1) rayPayloadInEXT uint executePayload;

void main() {
  const uint o = gl_LaunchIDEXT.x * kRowWords;
  ${READ_ATTR}
  executePayload = executePayload == 0u ? 0xC0DE0000u | uint(gl_PrimitiveID) : 0xD0D0D0D0u;  // 2nd run: wrong
}

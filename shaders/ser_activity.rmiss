#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_activity.glsl"
// The miss shader of the divergent scene: key kActivityMissKey, a little work.
layout(location = 0) rayPayloadInEXT ActivityPayload payload;

void main() {
  uint v = gl_LaunchIDEXT.x;
  for (uint k = 0u; k < 16u; ++k) v = pcgHash(v + k);
  payload.key = kActivityMissKey;
  payload.value = v;
}

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "ser_activity.glsl"
// The closest-hit shader of material ${MATERIAL}: a different amount of integer work per material, so that
// lanes running different materials diverge (what SER is meant to remove).
layout(location = 0) rayPayloadInEXT ActivityPayload payload;

const uint kMaterial = ${MATERIAL}u;

void main() {
  uint v = gl_PrimitiveID + gl_InstanceID * 2u + kMaterial * 0x9E3779B9u;
  for (uint k = 0u; k < 32u + 16u * kMaterial; ++k) v = pcgHash(v + k);
  payload.key = kMaterial;
  payload.value = v;
}

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#include "smoke.h"

layout(location = 0) rayPayloadInEXT SmokeOutput payload;
hitAttributeEXT vec2 barycentrics;

void main() {
  payload.hit = 1u;
  payload.t = gl_HitTEXT;
  payload.primitiveId = uint(gl_PrimitiveID);
  payload.missIndex = 0u;
  payload.barycentrics = barycentrics;
}

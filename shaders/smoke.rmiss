#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#include "smoke.h"

layout(location = 0) rayPayloadInEXT SmokeOutput payload;

void main() {
  payload.hit = 0u;
  payload.t = 0.0;
  payload.primitiveId = 0u;
  payload.missIndex = ${MISS_ID}u;
  payload.barycentrics = vec2(0.0);
}

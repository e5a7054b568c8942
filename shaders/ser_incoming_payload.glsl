// The probing closest-hit or miss of the incoming-payload pipelines: make a hit object (closest-hit: a miss
// recorded with the incoming ray; miss: a trace of row ray i % kRowPrimitives, a hit), execute it with the
// incoming payload, and leave in it what the executed shader wrote plus 0x00100000 (word 1: the payload right
// after the execute; word 0: the object's state; word 2: 1, the probe ran; words 4..6 and 7..9: the object's
// world ray origin and direction).

#include "ser_dialect.glsl"
#include "ser_row.glsl"
layout(location = 1) rayPayloadInEXT uint executePayload;
layout(location = 0) rayPayloadEXT uint tracePayload;

void probe(uint i) {
  const uint o = i * kRowWords;
  HitObject h;
#if defined(PROBE_MISS)
  hoTraceRay(h, tlas, gl_RayFlagsNoneEXT, 0xFFu, 0u, 1u, 0u, rowOrigin(i % kRowPrimitives), 0.0, kRowDirection,
             100.0, 0);
#else
  hoRecordMiss(h, gl_RayFlagsNoneEXT, 0u, gl_WorldRayOriginEXT, 0.0, gl_WorldRayDirectionEXT, 100.0);
#endif
  words[o] = (hoIsHit(h) ? 1u : 0u) | (hoIsMiss(h) ? 2u : 0u) | (hoIsEmpty(h) ? 4u : 0u);
  words[o + 2u] = 1u;
  const vec3 origin = hoGetWorldRayOrigin(h), direction = hoGetWorldRayDirection(h);
  for (uint c = 0u; c < 3u; ++c) {
    words[o + 4u + c] = floatBitsToUint(origin[c]);
    words[o + 7u + c] = floatBitsToUint(direction[c]);
  }
  executePayload = 0u;
  hoExecute(h, 1);
  words[o + 1u] = executePayload;
  executePayload += 0x00100000u;
}

// Triangle vertex positions of a from-query object made in a closest-hit or miss shader
// (framework/ser/row_pipelines.h): the probe proceeds a ray query to the end (closest-hit: the incoming ray;
// miss: row ray i % 16), records it with SBT record index 1, reads the positions (words 4..12) and executes it:
// hit record 1 (ser_positions.rchit) reads gl_HitTriangleVertexPositionsEXT (words 16..24). Words: 0 state,
// 1 primitive, 13 1 (the probe ran), 14 execute marker, 25..27 world ray origin; the incoming payload gets kQueryStageMarker (word 3 in ray generation).
#extension GL_EXT_ray_query : require
#include "ser_dialect.glsl"
#extension GL_EXT_ray_tracing_position_fetch : require
#include "ser_row.glsl"
layout(location = 0) hitObjectAttribute vec2 attr;
layout(location = 1) rayPayloadInEXT uint incomingPayload;
layout(location = 2) rayPayloadEXT uint executePayload;

void probe(uint i, vec3 origin) {
  const uint o = i * kRowWords;
  rayQueryEXT q;
  rayQueryInitializeEXT(q, tlas, gl_RayFlagsOpaqueEXT, 0xFFu, origin, 0.0, kRowDirection, 100.0);
  while (rayQueryProceedEXT(q)) {}
  HitObject h;
  hoRecordFromQuery(h, q, 1u, 0);
  words[o] = (hoIsHit(h) ? 1u : 0u) | (hoIsMiss(h) ? 2u : 0u) | (hoIsEmpty(h) ? 4u : 0u);
  if (hoIsHit(h)) {
    words[o + 1u] = uint(hoGetPrimitiveIndex(h));
    vec3 positions[3];
    hitObjectGetIntersectionTriangleVertexPositionsEXT(h, positions);
    for (uint v = 0u; v < 3u; ++v)
      for (uint c = 0u; c < 3u; ++c) words[o + 4u + 3u * v + c] = floatBitsToUint(positions[v][c]);
    const vec3 worldOrigin = hoGetWorldRayOrigin(h);
    for (uint c = 0u; c < 3u; ++c) words[o + 25u + c] = floatBitsToUint(worldOrigin[c]);
  }
  words[o + 13u] = 1u;
  executePayload = 0u;
  hoExecute(h, 2);
  words[o + 14u] = executePayload;
  incomingPayload = kQueryStageMarker;
}

// Record-from-query in a closest-hit or miss shader (framework/ser/query_pipelines.h; with STAGE_POSITIONS,
// the triangle vertex positions form of framework/ser/row_pipelines.h): the probe proceeds a ray query to the
// end (closest-hit: the incoming ray, which commits the triangle it hit; miss: row ray i % 16, which commits
// triangle i % 16), records it with SBT record index 1, reads it and executes it with a payload of its own:
// hit record 1's closest-hit must run. Words: 0 state, 1 primitive; the incoming payload gets
// kQueryStageMarker (word 3 in ray generation). Then
//   record-from-query: 2 SBT record index, 4 execute marker, 5 1 (the probe ran), 6 t-max, 7..9 world ray origin;
//   STAGE_POSITIONS: 4..12 the positions read through the object, 13 1 (the probe ran), 14 execute marker,
//   25..27 world ray origin; hit record 1 (ser_positions.rchit) writes gl_HitTriangleVertexPositionsEXT to 16..24.
#extension GL_EXT_ray_query : require
#include "ser_dialect.glsl"
#if defined(STAGE_POSITIONS)
#extension GL_EXT_ray_tracing_position_fetch : require
#endif
#include "ser_row.glsl"
layout(location = 0) hitObjectAttribute vec2 attr;
layout(location = 1) rayPayloadInEXT uint incomingPayload;
layout(location = 2) rayPayloadEXT uint executePayload;
#if defined(STAGE_POSITIONS)
const uint kRanWord = 13u, kMarkerWord = 14u, kOriginWord = 25u;
#else
const uint kRanWord = 5u, kMarkerWord = 4u, kOriginWord = 7u;
#endif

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
#if defined(STAGE_POSITIONS)
    vec3 positions[3];
    hitObjectGetIntersectionTriangleVertexPositionsEXT(h, positions);
    for (uint v = 0u; v < 3u; ++v)
      for (uint c = 0u; c < 3u; ++c) words[o + 4u + 3u * v + c] = floatBitsToUint(positions[v][c]);
#else
    words[o + 2u] = hoGetSbtRecordIndex(h);
    words[o + 6u] = floatBitsToUint(hoGetRayTMax(h));
#endif
    const vec3 worldOrigin = hoGetWorldRayOrigin(h);
    for (uint c = 0u; c < 3u; ++c) words[o + kOriginWord + c] = floatBitsToUint(worldOrigin[c]);
  }
  words[o + kRanWord] = 1u;
  executePayload = 0u;
  hoExecute(h, 2);
  words[o + kMarkerWord] = executePayload;
  incomingPayload = kQueryStageMarker;
}

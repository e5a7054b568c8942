// probeRay(i), the probe itself (included by ser_probe.glsl where PROBE_HERE): make hit object h for ray i
// as CONSTRUCT_<name> says, reorder it as REORDER_<name> says, record its getters, then execute it with a
// payload that tells the executed shader to capture. The names are ProbeKey's (constructName,
// probeReorderName in framework/ser/probe.h). The trace payload is location 3; record-hit takes its values
// from hitInputs[i] and the attributes from the attribute variables.
#define TRACE_ARGS \
  h, tlas, r.flags, r.cullMask, r.sbtOffset, r.sbtStride, r.missIndex, r.origin, r.tMin, r.direction, r.tMax

#if defined(CONSTRUCT_record_hit)
// Record-hit gets the low 4 bits of the ray's SBT offset and stride, as traceRayEXT uses them: whether
// record-hit must ignore the bits above is not written down (README, "Driver and compiler issues found").
#define RECORD_HIT(attributeLocation) \
  hoRecordHit(h, tlas, hit.instanceId, hit.primitiveId, hit.geometryIndex, hit.hitKind, r.sbtOffset & 0xFu, \
              r.sbtStride & 0xFu, r.origin, r.tMin, r.direction, hit.t, attributeLocation)
#elif defined(CONSTRUCT_record_hit_with_index)
#define RECORD_HIT(attributeLocation) \
  hoRecordHitWithIndex(h, tlas, hit.instanceId, hit.primitiveId, hit.geometryIndex, hit.hitKind, \
                       hit.sbtRecordIndex, r.origin, r.tMin, r.direction, hit.t, attributeLocation)
#endif

void probeRay(uint i) {
  const RayInput r = rays[i];
  const HitInput hit = hitInputs[i];
  HitObject h;
  hoRecordEmpty(h);
  executePayload.mode = CAPTURE;
  executePayload.marker = 0u;
  executePayload.tail = 0u;

  // Make the object. The fused trace forms trace, reorder and execute at once.
#if defined(REORDER_trace_reorder_execute)
  hoTraceReorderExecute(TRACE_ARGS, EXEC_LOCATION);
#elif defined(REORDER_trace_reorder_execute_hint)
  hoTraceReorderExecute(TRACE_ARGS, hintFor(i, h), reorderBits, EXEC_LOCATION);
#elif defined(CONSTRUCT_trace)
  hoTraceRay(TRACE_ARGS, 3);
#elif defined(CONSTRUCT_set_sbt_record_index)
  // hitInputs[i] holds another record of the same intersection type for certain hits (recordHitInputs);
  // executing must then run that record's shader.
  hoTraceRay(TRACE_ARGS, 3);
  if (hit.valid != 0u) hoSetSbtRecordIndex(h, hit.sbtRecordIndex);
#elif defined(CONSTRUCT_record_from_query) || defined(CONSTRUCT_record_from_query_hit_kind)
  // Every triangle candidate is confirmed, which is what a trace with accepting (or no) any-hit shaders
  // commits; the family only uses scenes where that holds. The SBT record index is passed in
  // (hitInputs[i]); the hitKind overload's 0x12 must be ignored for triangles (kind from the query).
  rayQueryEXT q;
  rayQueryInitializeEXT(q, tlas, r.flags, r.cullMask, r.origin, r.tMin, r.direction, r.tMax);
  while (rayQueryProceedEXT(q))
    if (rayQueryGetIntersectionTypeEXT(q, false) == gl_RayQueryCandidateIntersectionTriangleEXT)
      rayQueryConfirmIntersectionEXT(q);
#if defined(CONSTRUCT_record_from_query)
  hoRecordFromQuery(h, q, hit.sbtRecordIndex, 0);
#else
  hoRecordFromQuery(h, q, hit.sbtRecordIndex, 0, 0x12u);
#endif
#elif defined(CONSTRUCT_record_miss)
  hoRecordMiss(h, r.flags, r.missIndex & 0xFFFFu, r.origin, r.tMin, r.direction, r.tMax);
#elif defined(CONSTRUCT_record_empty)
  hoRecordEmpty(h);
#elif defined(CONSTRUCT_record_hit) || defined(CONSTRUCT_record_hit_with_index)
  if (hit.valid != 0u) {
    if (isTriangleKind(hit.hitKind)) {
      triangleAttributes = hit.attributes.xy;
      RECORD_HIT(0);
    } else {
      sphereAttributes = hit.attributes.xyz;
      RECORD_HIT(1);
    }
  }
#else
#error "no construction of that name (CONSTRUCT_*)"
#endif

  // Reorder between making the object and using it.
#if defined(REORDER_none) || defined(REORDER_reorder_execute) || defined(REORDER_reorder_execute_hint) || \
    defined(REORDER_trace_reorder_execute) || defined(REORDER_trace_reorder_execute_hint)
#elif defined(REORDER_thread)
  reorderThread(h);
#elif defined(REORDER_thread_hint)
  reorderThread(h, hintFor(i, h), reorderBits);
#elif defined(REORDER_execute_then_reorder)
  // The object must outlive its own execution and a reorder after it.
  hoExecute(h, EXEC_LOCATION);
  reorderThread(h);
#elif defined(REORDER_two_hit_objects)
  // A second object, a miss recorded with the ray's miss index, must come through the reorder of the first
  // unchanged (its state and SBT record are read after it, next to the first object's getters).
  HitObject h2;
  hoRecordMiss(h2, r.flags, r.missIndex & 0xFFFFu, r.origin, r.tMin, r.direction, r.tMax);
  reorderThread(h);
#elif defined(REORDER_both_payloads)
  // Words in both payloads (the trace's at location 3, the execute's) must come through a hinted reorder;
  // the execute payload's words are then cleared, so that its check after the execute is the usual one.
  tracePayload.marker = livePayloadWord(i, 0u);
  tracePayload.tail = livePayloadWord(i, 1u);
  executePayload.marker = livePayloadWord(i, 2u);
  executePayload.tail = livePayloadWord(i, 3u);
  reorderThread(h, hintFor(i, h), reorderBits);
  const uvec4 live = uvec4(tracePayload.marker, tracePayload.tail, executePayload.marker, executePayload.tail);
  executePayload.marker = 0u;
  executePayload.tail = 0u;
#elif defined(REORDER_repeated)
  reorderThread(h);
  reorderThread(h, hintFor(i, h), reorderBits);
  reorderThread(hintFor(i, h), reorderBits);
#else
#error "no reorder of that name (REORDER_*)"
#endif

  recordGetters(i, h);

  // Execute, where no form above has.
#if defined(REORDER_execute_then_reorder) || defined(REORDER_trace_reorder_execute) || \
    defined(REORDER_trace_reorder_execute_hint)
#elif defined(REORDER_reorder_execute)
  hoReorderExecute(h, EXEC_LOCATION);
#elif defined(REORDER_reorder_execute_hint)
  hoReorderExecute(h, hintFor(i, h), reorderBits, EXEC_LOCATION);
#else
#if defined(REORDER_two_hit_objects)
  probes[i].secondState = (hoIsHit(h2) ? kStateHit : 0u) | (hoIsMiss(h2) ? kStateMiss : 0u) |
                          (hoIsEmpty(h2) ? kStateEmpty : 0u);
  probes[i].secondSbtIndex = hoGetSbtRecordIndex(h2);
#elif defined(REORDER_both_payloads)
  probes[i].livePayloads = live;
#endif
  hoExecute(h, EXEC_LOCATION);
#endif

  // What the executed shader left in the payload (nothing for an empty object).
  probes[i].payloadMarker = executePayload.marker;
  probes[i].payloadTail = executePayload.tail;
}

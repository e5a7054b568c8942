#version 460
${EXTENSIONS}
${COMMON}
layout(location = 0) rayPayloadInEXT Payload payload;
layout(location = 1) rayPayloadEXT Payload nestedPayload;
hitAttributeEXT vec2 barycentrics;

void main() {
  payload.marker = 0xC0DE0000u | shaderRecord.id;
  payload.t = gl_HitTEXT;
  payload.customIndex = gl_InstanceCustomIndexEXT;
  payload.instanceId = gl_InstanceID;
  payload.primitive = gl_PrimitiveID;
  payload.geometry = gl_GeometryIndexEXT;
  payload.hitKind = gl_HitKindEXT;
  payload.flags = gl_IncomingRayFlagsEXT;
  payload.tMin = gl_RayTminEXT;
  payload.worldOrigin = gl_WorldRayOriginEXT;
  payload.worldDirection = gl_WorldRayDirectionEXT;
  payload.objectOrigin = gl_ObjectRayOriginEXT;
  payload.attributes = vec3(barycentrics, 0.0);
  payload.calls += 1u;
#if IN_CLOSEST_HIT
  // Hit objects in a closest-hit shader (the executed one, on instance 1, does not recurse): a trace towards
  // instance 1, its getters in words 70-73, then executed with the nested payload.
  if (gl_InstanceID == 0) {
    const uint w = gl_LaunchIDEXT.x * kWords;
    hitObjectEXT h;
    hitObjectTraceRayEXT(h, tlas, 0u, 0xFFu, 0u, 1u, 1u, vec3(10.0, 0.0, 0.0), 0.25, vec3(0.0, 0.0, 1.0), 100.0, 1);
    outBuffer.words[w + 70u] = (hitObjectIsHitEXT(h) ? 1u : 0u) | (hitObjectIsMissEXT(h) ? 2u : 0u);
    outBuffer.words[w + 71u] = uint(hitObjectGetInstanceIdEXT(h));
    outBuffer.words[w + 72u] = hitObjectGetShaderBindingTableRecordIndexEXT(h);
    outBuffer.words[w + 73u] = floatBitsToUint(hitObjectGetRayTMaxEXT(h));
    nestedPayload.marker = 0u;
    nestedPayload.calls = 0u;
    hitObjectExecuteShaderEXT(h, 1);
    outBuffer.words[w + 74u] = nestedPayload.marker;
    outBuffer.words[w + 75u] = nestedPayload.instanceId;
    outBuffer.words[w + 76u] = nestedPayload.calls;
  }
#endif
#if NESTED
  // A plain trace from the executed shader: a ray that misses everything, into miss record 1.
  nestedPayload.marker = 0u;
  nestedPayload.calls = 0u;
  traceRayEXT(tlas, gl_RayFlagsNoneEXT, 0xFF, 0, 1, 1, vec3(500.0, 0.0, 0.0), 0.0, vec3(0.0, 0.0, 1.0), 9.0, 1);
  payload.nested = nestedPayload.marker;
#endif
}

#version 460
${EXTENSIONS}
${COMMON}
layout(location = 0) rayPayloadInEXT Payload payload;
layout(location = 1) rayPayloadEXT Payload nestedPayload;

void main() {
  payload.marker = 0xC0DE0000u | shaderRecord.id;
  payload.t = gl_RayTmaxEXT;
  payload.flags = gl_IncomingRayFlagsEXT;
  payload.tMin = gl_RayTminEXT;
  payload.worldOrigin = gl_WorldRayOriginEXT;
  payload.worldDirection = gl_WorldRayDirectionEXT;
  payload.calls += 1u;
#if IN_MISS
  // Hit objects in a miss shader: a recorded miss (words 70-73), a trace towards instance 0 (74-76) and its
  // execute (77-78).
  const uint w = gl_LaunchIDEXT.x * kWords;
  hitObjectEXT m;
  hitObjectRecordMissEXT(m, 0u, 0u, vec3(1.0, 2.0, 3.0), 0.5, vec3(0.0, 0.0, 1.0), 7.0);
  outBuffer.words[w + 70u] = (hitObjectIsHitEXT(m) ? 1u : 0u) | (hitObjectIsMissEXT(m) ? 2u : 0u);
  outBuffer.words[w + 71u] = hitObjectGetShaderBindingTableRecordIndexEXT(m);
  outBuffer.words[w + 72u] = floatBitsToUint(hitObjectGetRayTMinEXT(m));
  outBuffer.words[w + 73u] = floatBitsToUint(hitObjectGetRayTMaxEXT(m));
  hitObjectEXT h;
  hitObjectTraceRayEXT(h, tlas, 0u, 0xFFu, 0u, 1u, 0u, vec3(0.0), 0.25, vec3(0.0, 0.0, 1.0), 100.0, 1);
  outBuffer.words[w + 74u] = (hitObjectIsHitEXT(h) ? 1u : 0u) | (hitObjectIsMissEXT(h) ? 2u : 0u);
  outBuffer.words[w + 75u] = uint(hitObjectGetInstanceIdEXT(h));
  outBuffer.words[w + 76u] = floatBitsToUint(hitObjectGetRayTMaxEXT(h));
  nestedPayload.marker = 0u;
  nestedPayload.calls = 0u;
  hitObjectExecuteShaderEXT(h, 1);
  outBuffer.words[w + 77u] = nestedPayload.marker;
  outBuffer.words[w + 78u] = nestedPayload.calls;
#endif
}

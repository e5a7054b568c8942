// Every closest-hit / miss built-in of the current invocation as a CaptureRecord (capture.h).
// `recordId` is the id stored in the shader's SBT record. A miss shader defines CAPTURE_MISS first.

#ifndef CAPTURE_MISS
CaptureRecord capturedHit(uint recordId, vec4 attributes) {
  CaptureRecord r;
  r.shader = kCaptureHit;
  r.shaderRecord = recordId;
  r.instanceId = uint(gl_InstanceID);
  r.instanceCustomIndex = uint(gl_InstanceCustomIndexEXT);
  r.geometryIndex = uint(gl_GeometryIndexEXT);
  r.primitiveId = uint(gl_PrimitiveID);
  r.hitKind = gl_HitKindEXT;
  r.rayFlags = gl_IncomingRayFlagsEXT;
  r.tMin = gl_RayTminEXT;
  r.tMax = gl_RayTmaxEXT;
  r.t = gl_HitTEXT;
  r.worldOrigin = gl_WorldRayOriginEXT;
  r.worldDirection = gl_WorldRayDirectionEXT;
  r.objectOrigin = gl_ObjectRayOriginEXT;
  r.objectDirection = gl_ObjectRayDirectionEXT;
  r.objectToWorld = gl_ObjectToWorldEXT;
  r.worldToObject = gl_WorldToObjectEXT;
  r.attributes = attributes;
  return r;
}
#else
CaptureRecord capturedMiss(uint recordId) {
  CaptureRecord r;
  r.shader = kCaptureMiss;
  r.shaderRecord = recordId;
  r.instanceId = 0u;
  r.instanceCustomIndex = 0u;
  r.geometryIndex = 0u;
  r.primitiveId = 0u;
  r.hitKind = 0u;
  r.rayFlags = gl_IncomingRayFlagsEXT;
  r.tMin = gl_RayTminEXT;
  r.tMax = gl_RayTmaxEXT;
  r.t = 0.0;
  r.worldOrigin = gl_WorldRayOriginEXT;
  r.worldDirection = gl_WorldRayDirectionEXT;
  r.objectOrigin = vec3(0.0);
  r.objectDirection = vec3(0.0);
  r.objectToWorld = mat4x3(0.0);
  r.worldToObject = mat4x3(0.0);
  r.attributes = vec4(0.0);
  return r;
}
#endif

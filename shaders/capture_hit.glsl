// The body of both capture closest-hit shaders; ATTRIBUTES_TO_VEC4 turns the group's hit attribute into
// CaptureRecord::attributes.
layout(location = 0) rayPayloadInEXT CaptureRecord payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };

void captureHit(vec4 attributes) {
  payload.shader = 1u;
  payload.shaderRecord = recordId;
  payload.instanceId = uint(gl_InstanceID);
  payload.instanceCustomIndex = uint(gl_InstanceCustomIndexEXT);
  payload.geometryIndex = uint(gl_GeometryIndexEXT);
  payload.primitiveId = uint(gl_PrimitiveID);
  payload.hitKind = gl_HitKindEXT;
  payload.rayFlags = gl_IncomingRayFlagsEXT;
  payload.tMin = gl_RayTminEXT;
  payload.tMax = gl_RayTmaxEXT;
  payload.t = gl_HitTEXT;
  payload.worldOrigin = gl_WorldRayOriginEXT;
  payload.worldDirection = gl_WorldRayDirectionEXT;
  payload.objectOrigin = gl_ObjectRayOriginEXT;
  payload.objectDirection = gl_ObjectRayDirectionEXT;
  payload.objectToWorld = gl_ObjectToWorldEXT;
  payload.worldToObject = gl_WorldToObjectEXT;
  payload.attributes = attributes;
}

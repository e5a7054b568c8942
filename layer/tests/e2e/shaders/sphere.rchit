#version 460
${COMMON}
layout(location = 0) rayPayloadInEXT Payload payload;
hitAttributeEXT vec3 attributes;

void main() {
  payload.marker = 0xC0DE0000u | shaderRecord.id;
  payload.t = gl_HitTEXT;
  payload.customIndex = gl_InstanceCustomIndexEXT;
  payload.instanceId = gl_InstanceID;
  payload.primitive = gl_PrimitiveID;
  payload.hitKind = gl_HitKindEXT;
  payload.attributes = attributes;
  payload.calls += 1u;
}

#version 460
${COMMON}
layout(location = 2) rayPayloadInEXT OtherPayload payload;

void main() {
  payload.marker = 0xC0DE0000u | shaderRecord.id;
  payload.calls += 1u;
  payload.t = gl_HitTEXT;
}

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "capture.glsl"

layout(location = 0) rayPayloadInEXT CaptureRecord payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };

void main() {
  payload.shader = 2u;
  payload.shaderRecord = recordId;
  payload.rayFlags = gl_IncomingRayFlagsEXT;
  payload.tMin = gl_RayTminEXT;
  payload.tMax = gl_RayTmaxEXT;
  payload.worldOrigin = gl_WorldRayOriginEXT;
  payload.worldDirection = gl_WorldRayDirectionEXT;
}

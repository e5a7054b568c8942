#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "capture.h"
#include "capture_builtins.glsl"

layout(location = 0) rayPayloadInEXT CaptureRecord payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };
hitAttributeEXT vec3 normal;

void main() { payload = capturedHit(recordId, vec4(normal, 0.0)); }

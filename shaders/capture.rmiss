#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#define CAPTURE_MISS
#include "capture.h"
#include "capture_builtins.glsl"

layout(location = 0) rayPayloadInEXT CaptureRecord payload;
layout(shaderRecordEXT, std430) buffer ShaderRecord { uint recordId; };

void main() { payload = capturedMiss(recordId); }

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#include "capture.glsl"
#include "capture_hit.glsl"

hitAttributeEXT vec3 normal;

void main() { captureHit(vec4(normal, 0.0)); }

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#define SER_EXT
#define STAGE_POSITIONS
#include "ser_query_stage.glsl"

void main() { probe(gl_LaunchIDEXT.x, rowOrigin(gl_LaunchIDEXT.x % kRowPrimitives)); }

#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require
#define PROBE_MISS
#define SER_${DIALECT}
#include "ser_incoming_payload.glsl"

void main() { probe(gl_LaunchIDEXT.x); }

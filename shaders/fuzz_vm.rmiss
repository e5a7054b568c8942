#version 460
#define FUZZ_VM_QUERIES_${QUERIES}
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#if defined(FUZZ_VM_QUERIES_1)
#extension GL_EXT_ray_query : require
#endif
// Generated SER programs, interpreted in the miss shader fuzz_vm_launch.rgen's ray reaches (fuzz_vm.glsl).
#define SER_${DIALECT}
#include "fuzz_vm.glsl"

layout(location = 3) rayPayloadInEXT uint launcher;

void main() { runProgram(); }

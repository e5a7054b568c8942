// The suite's one integer hash (PCG output permutation), for per-lane values and pseudo-random scenes;
// framework/ser/probe.h's pcgHash mirrors it on the CPU.
#ifndef PCG_HASH_GLSL
#define PCG_HASH_GLSL
uint pcgHash(uint v) {
  const uint s = v * 747796405u + 2891336453u;
  const uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
  return (w >> 22u) ^ w;
}
#endif

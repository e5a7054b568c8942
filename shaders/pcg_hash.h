// The suite's one integer hash (PCG output permutation), for per-lane values and pseudo-random scenes:
// the same function in the shaders and on the CPU (cpp_glsl.h).
#ifndef SER_PCG_HASH_H
#define SER_PCG_HASH_H
#include "cpp_glsl.h"
SER_SHARED_BEGIN

SER_FN uint pcgHash(uint v) {
  const uint s = v * 747796405u + 2891336453u;
  const uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
  return (w >> 22u) ^ w;
}

// The bits of a finite, normal float made from hash bits x: sign and mantissa kept, the exponent set to
// 2^-1, so a magnitude in [0.5, 1) (never flushed, never NaN).
SER_FN uint finiteFloatBits(uint x) { return (x & 0x807FFFFFu) | 0x3F000000u; }

SER_SHARED_END
#endif  // SER_PCG_HASH_H

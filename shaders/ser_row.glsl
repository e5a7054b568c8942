// The row scene (framework/ser/row.h): bindings, the rays and the per-primitive words, for every stage of
// the attribute, SBT-index and trace-payload pipelines.
layout(set = 0, binding = 0) uniform accelerationStructureEXT tlas;
layout(set = 0, binding = 1, scalar) buffer Words { uint words[]; };
layout(set = 0, binding = 2, scalar) readonly buffer Control { uint control[8]; };

const uint kRowPrimitives = 16u;
const uint kRowWords = 32u;

#include "pcg_hash.glsl"
// Word j of primitive k; a float lane gets its exponent forced into [0.5, 2) (finite, normal).
uint rowWord(uint k, uint j, bool floatLane) {
  const uint w = pcgHash(k * 8u + j);
  return floatLane ? (w & 0x807FFFFFu) | 0x3F000000u : w;
}
const float kRowShift = 64.0;  // the instance's translation along x
vec3 rowOrigin(uint i) { return vec3(i < kRowPrimitives ? kRowShift + float(i) + 0.125 : -4.0, 0.125, 0.0); }
const vec3 kRowDirection = vec3(0.0, 0.0, 1.0);

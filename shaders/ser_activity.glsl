// The divergent scene of the reorder activity cases and the SER benchmark (framework/ser/activity.h
// mirrors every constant here): a kGridSide x kGridSide grid of unit quads, one instance each, spaced 2
// apart in the z = 0 plane; instance t uses material materialOf(t), which is also its SBT hit record and
// its closest-hit shader (ser_activity.rchit, one module per material). Ray i aims at a pseudo-random
// instance (or, one ray in eight, at the gap beside it: a miss), so neighbouring lanes run different shaders.
//
// Bindings: 0 TLAS, 1 one result word per ray (what the executed shader computed), 2 activity records
// (kActivityWords per ray; only written when recording).

const uint kGridSide = 16u;
const uint kInstances = kGridSide * kGridSide;
const uint kMaterials = 8u;
const uint kMissKey = kMaterials;  // the key of a ray that misses: the miss shader
const uint kActivityWords = 17u;

struct ActivityPayload {
  uint key;    // the material whose shader ran (kMissKey: the miss shader)
  uint value;  // what it computed
};

#include "pcg_hash.h"

uint materialOf(uint instance) { return pcgHash(instance ^ 0xA5A5u) % kMaterials; }

// Ray i: straight down +z from z = -1 onto the centre of its target instance, jittered by at most a quarter
// of the quad's half-size away from any edge; a miss ray aims at the empty corner between four quads.
void activityRay(uint i, out vec3 origin, out vec3 direction) {
  const uint h = pcgHash(i);
  const uint target = h % kInstances;
  const bool miss = ((h >> 16u) & 7u) == 0u;
  const vec2 centre = vec2(float(target % kGridSide), float(target / kGridSide)) * 2.0;
  const vec2 jitter = (vec2(float((h >> 20u) & 15u), float((h >> 24u) & 15u)) / 15.0 - 0.5) * 0.25;
  origin = vec3(centre + (miss ? vec2(1.0) : jitter), -1.0);
  direction = vec3(0.0, 0.0, 1.0);
}

// The key ray i will carry, known before it is traced (framework/ser/activity.cpp: activityExpectedKey).
uint activityKey(uint i) {
  const uint h = pcgHash(i);
  return ((h >> 16u) & 7u) == 0u ? kMissKey : materialOf(h % kInstances);
}
